//! The rapier world of a scene, built once: `rapier3d-mjcf` reads the MJCF file (includes,
//! defaults and classes, geoms with their friction and contype/conaffinity), and nudge then
//! turns its bodies into what the scene conventions say they are, instead of keeping the
//! loader's joints:
//! - the robot (body `robot`, slide x, slide y, hinge z) becomes a dynamic body that moves in
//!   x, y and turns about z only, driven by the velocity actuators' law (see the bridge);
//! - a movable object with a free joint becomes a free dynamic body; one with slide x, y, z and
//!   hinge z a dynamic body that may turn only about z;
//! - every other body is fixed (the world's geoms, the floor, static obstacles).
//!
//! Friction follows MuJoCo's rule, applied per contact pair by [`PriorityFriction`]: the
//! sliding friction of the geom with the higher `priority`, or the larger of the two when the
//! priorities are equal. Colliders have no restitution (MuJoCo has none).

use super::super::EngineError;
use crate::scene::{ObjectJoints, Scene};
use rapier3d::prelude::*;
use rapier3d_mjcf::mjcf_rs::body::{Geom, GeomType};
use rapier3d_mjcf::mjcf_rs::compiler::InertiaFromGeom;
use rapier3d_mjcf::mjcf_rs::{Model as MjcfModel, Pose as MjcfPose};
use rapier3d_mjcf::{MjcfLoaderOptions, MjcfRobot};
use std::collections::HashMap;

/// What a collider stands for in the scene conventions.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Role {
    Robot,
    Object(usize),
    /// A static obstacle (index into [`World::obstacle_labels`]).
    Obstacle(usize),
    Floor,
}

/// The rapier bodies of the robot or of one object.
#[derive(Clone, Debug)]
pub(super) struct MovingBody {
    pub handle: RigidBodyHandle,
    /// The body's world pose at zero joint values (the MJCF body frame).
    pub origin: Pose,
}

/// The scene in rapier at its load pose; every restore starts from a copy of it.
#[derive(Clone)]
pub(super) struct World {
    pub bodies: RigidBodySet,
    pub colliders: ColliderSet,
    pub gravity: Vector,
    pub robot: MovingBody,
    pub objects: Vec<MovingBody>,
    pub roles: HashMap<ColliderHandle, Role>,
    /// `'name'` of each static obstacle collider (or `an unnamed geom of body 'b'`).
    pub obstacle_labels: Vec<String>,
    /// Colliders of the robot, the objects and the obstacles, in that order of interest.
    pub robot_colliders: Vec<ColliderHandle>,
    pub object_colliders: Vec<Vec<ColliderHandle>>,
    pub obstacle_colliders: Vec<ColliderHandle>,
    pub friction: PriorityFriction,
}

/// MuJoCo's friction choice for a contact pair (geom `priority`, then the maximum), as a
/// rapier contact-modification hook.
#[derive(Clone, Debug, Default)]
pub(super) struct PriorityFriction {
    /// Each collider's MJCF `priority` and sliding friction.
    geoms: HashMap<ColliderHandle, (i32, Real)>,
}

impl PriorityFriction {
    fn pair(&self, a: ColliderHandle, b: ColliderHandle) -> Option<Real> {
        let (&(pa, fa), &(pb, fb)) = (self.geoms.get(&a)?, self.geoms.get(&b)?);
        Some(match pa.cmp(&pb) {
            std::cmp::Ordering::Greater => fa,
            std::cmp::Ordering::Less => fb,
            std::cmp::Ordering::Equal => fa.max(fb),
        })
    }
}

impl PhysicsHooks for PriorityFriction {
    fn modify_solver_contacts(&self, ctx: &mut ContactModificationContext) {
        if let (Some(f), Some(rigid)) = (self.pair(ctx.collider1, ctx.collider2), ctx.rigid_mut()) {
            *rigid.friction = f;
        }
    }
}

/// A geom as load errors and obstacle labels name it: `'wall_a'`, or by its body when unnamed.
fn geom_label(g: &Geom, body: &str) -> String {
    match &g.name {
        Some(name) => format!("'{name}'"),
        None => format!("an unnamed geom of body '{body}'"),
    }
}

/// The collider of a mesh geom: the convex hull of its mesh's inline vertices (scaled), at the
/// geom's pose, with the geom's mass when the body's inertia comes from its geoms (else none:
/// the body's `<inertial>` holds it), its friction and its contact bits as the loader sets them.
///
/// # Errors
/// What keeps the hull from being built, for the caller to name the geom: a mesh read from a
/// file (the bridge has no mesh-file reader), a reference pose, vertices that span no volume.
fn mesh_collider(model: &MjcfModel, g: &Geom, geom_mass: bool) -> Result<Collider, String> {
    let name = g.mesh.as_deref().ok_or("a mesh geom without a mesh= attribute")?;
    let mesh = model.assets.mesh(name).ok_or_else(|| format!("mesh '{name}' is not declared in <asset>"))?;
    let Some(vertices) = &mesh.inline_vertices else {
        return Err(format!("mesh '{name}' is read from the file '{}'; the rapier bridge builds meshes given by inline vertex= data only", mesh.file.as_deref().unwrap_or("")));
    };
    if mesh.refpose != MjcfPose::IDENTITY {
        return Err(format!("mesh '{name}' has a reference pose (refpos/refquat), which the rapier bridge does not apply"));
    }
    let points: Vec<Vector> = vertices.chunks_exact(3).map(|p| Vector::new((p[0] * mesh.scale[0]) as Real, (p[1] * mesh.scale[1]) as Real, (p[2] * mesh.scale[2]) as Real)).collect();
    let shape = SharedShape::convex_hull(&points).ok_or_else(|| format!("the {} vertices of mesh '{name}' span no volume", points.len()))?;
    let bits = Group::from(g.contype | g.conaffinity);
    let builder = ColliderBuilder::new(shape)
        .position(Pose::from(g.pose))
        .friction(g.friction[0] as Real)
        .collision_groups(InteractionGroups::all().with_memberships(bits).with_filter(bits))
        .active_hooks(ActiveHooks::FILTER_CONTACT_PAIRS | ActiveHooks::MODIFY_SOLVER_CONTACTS);
    let builder = match (geom_mass, g.mass) {
        (false, _) => builder.density(0.0),
        (true, Some(mass)) => builder.mass(mass as Real),
        (true, None) => builder.density(g.density.unwrap_or(model.compiler.inertia_density) as Real),
    };
    Ok(builder.build())
}

fn load_error(scene: &Scene, element: impl Into<String>, message: impl Into<String>) -> EngineError {
    EngineError::RapierLoad { path: scene.path.clone(), element: element.into(), message: message.into() }
}

impl World {
    /// Loads `scene`'s file with `rapier3d-mjcf` (plane geoms included: they are the floor).
    ///
    /// # Errors
    /// [`EngineError::RapierLoad`] when the loader refuses the file, or a colliding geom has no
    /// rapier collider (a mesh read from a file, a heightfield), or the scene has bodies the
    /// bridge does not map (child bodies of the robot or of an object).
    pub fn load(scene: &Scene) -> Result<World, EngineError> {
        let options = MjcfLoaderOptions { skip_plane_geoms: false, ..Default::default() };
        let xml = super::include::expand(&scene.path)?;
        let folder = scene.path.parent().unwrap_or(std::path::Path::new("."));
        let (robot, model) = MjcfRobot::from_str(&xml, options, folder)
            .map_err(|e| load_error(scene, "the file", format!("{:#}", e).replace('\n', " ")))?;
        let mut bodies = RigidBodySet::new();
        let mut colliders = ColliderSet::new();
        let mut roles = HashMap::new();
        let mut obstacle_labels = Vec::new();
        let mut robot_part: Option<MovingBody> = None;
        let mut objects: Vec<Option<MovingBody>> = vec![None; scene.objects.len()];
        let mut robot_colliders = Vec::new();
        let mut object_colliders = vec![Vec::new(); scene.objects.len()];
        let mut obstacle_colliders = Vec::new();
        let mut friction = PriorityFriction::default();
        // rapier3d-mjcf honours these through hooks of its own, which the friction rule replaces.
        if !robot.contact_pairs.is_empty() {
            return Err(load_error(scene, "<contact><pair>", "explicit contact pairs are not supported by the rapier bridge"));
        }
        if !robot.contact_excludes.is_empty() {
            return Err(load_error(scene, "<contact><exclude>", "contact excludes are not supported by the rapier bridge"));
        }
        // Which MJCF bodies are the robot's and the objects' subtrees (their child bodies would
        // need the welds the bridge does not build).
        let names: Vec<Option<String>> = robot.bodies.iter().map(|b| b.name.clone()).collect();
        for (index, body) in robot.bodies.into_iter().enumerate() {
            let label = names[index].clone().unwrap_or_else(|| format!("#{index}"));
            if body.is_intermediate {
                if !body.colliders.is_empty() {
                    return Err(load_error(scene, format!("body '{label}'"), "geoms on a joint's intermediate body"));
                }
                continue;
            }
            let object = names[index].as_deref().and_then(|n| scene.object_index(n));
            let is_robot = names[index].as_deref() == Some("robot");
            let mut rb = body.body;
            // Sleeping would freeze bodies by a rule of rapier's own; rest is nudge's rule.
            rb.activation_mut().normalized_linear_threshold = -1.0;
            rb.activation_mut().angular_threshold = -1.0;
            let role_of_body = if is_robot {
                rb.set_body_type(RigidBodyType::Dynamic, false);
                rb.set_enabled_translations(true, true, false, false);
                rb.set_enabled_rotations(false, false, true, false);
                Role::Robot
            } else if let Some(i) = object {
                rb.set_body_type(RigidBodyType::Dynamic, false);
                if scene.objects[i].joints == ObjectJoints::Planar {
                    rb.set_enabled_rotations(false, false, true, false);
                }
                Role::Object(i)
            } else {
                rb.set_body_type(RigidBodyType::Fixed, false);
                Role::Floor
            };
            let origin = *rb.position();
            let handle = bodies.insert(rb);
            // The loader makes one collider per colliding geom of the body, in the body's order,
            // except for meshes: without its mesh-loader features it drops every one. MuJoCo
            // collides with a mesh's convex hull, so the bridge builds that hull itself.
            let entry = &model.bodies[body.mjcf_body_id];
            let colliding: Vec<&Geom> = entry.body.geoms.iter().filter(|g| g.contype != 0 || g.conaffinity != 0).collect();
            let geom_mass = match model.compiler.inertia_from_geom {
                InertiaFromGeom::True => true,
                InertiaFromGeom::Auto => entry.body.inertial.is_none(),
                InertiaFromGeom::False => false,
            };
            let mut loaded = body.colliders.into_iter();
            for g in colliding {
                let mut c = if g.type_ == GeomType::Mesh {
                    mesh_collider(&model, g, geom_mass).map_err(|message| load_error(scene, geom_label(g, &label), message))?
                } else if matches!(g.type_, GeomType::Hfield | GeomType::Sdf) {
                    return Err(load_error(scene, geom_label(g, &label), "heightfield and SDF geoms have no rapier counterpart in the bridge"));
                } else {
                    let Some(c) = loaded.next() else { break };
                    c
                };
                c.set_friction_combine_rule(CoefficientCombineRule::Max);
                c.set_restitution(0.0);
                c.set_restitution_combine_rule(CoefficientCombineRule::Min);
                let is_plane = c.shape().as_halfspace().is_some();
                let h = colliders.insert_with_parent(c, handle, &mut bodies);
                friction.geoms.insert(h, (g.priority, g.friction[0] as Real));
                let role = match role_of_body {
                    Role::Floor if is_plane => Role::Floor,
                    Role::Floor => {
                        obstacle_labels.push(geom_label(g, &label));
                        obstacle_colliders.push(h);
                        Role::Obstacle(obstacle_labels.len() - 1)
                    }
                    Role::Robot => {
                        robot_colliders.push(h);
                        Role::Robot
                    }
                    Role::Object(i) => {
                        object_colliders[i].push(h);
                        Role::Object(i)
                    }
                    Role::Obstacle(_) => unreachable!("bodies are never obstacles, their geoms are"),
                };
                roles.insert(h, role);
            }
            match role_of_body {
                Role::Robot => robot_part = Some(MovingBody { handle, origin }),
                Role::Object(i) => objects[i] = Some(MovingBody { handle, origin }),
                _ => {}
            }
        }
        let robot_part = robot_part.ok_or_else(|| load_error(scene, "body 'robot'", "the loader made no body of it"))?;
        let mut moving = Vec::with_capacity(objects.len());
        for (i, o) in objects.into_iter().enumerate() {
            moving.push(o.ok_or_else(|| load_error(scene, format!("body '{}'", scene.objects[i].name), "the loader made no body of it"))?);
        }
        // The loader drops geoms it cannot represent (meshes without a mesh loader, heightfields)
        // without a word: count them against what MuJoCo compiled.
        if robot_colliders.len() != scene.robot.geoms.len() {
            return Err(load_error(scene, "body 'robot'", format!("rapier built {} of its {} colliding geoms (meshes and other geoms rapier3d-mjcf cannot load, or geoms of child bodies, are not supported)", robot_colliders.len(), scene.robot.geoms.len())));
        }
        for (o, got) in scene.objects.iter().zip(&object_colliders) {
            if got.len() != o.geoms.len() {
                return Err(load_error(scene, format!("body '{}'", o.name), format!("rapier built {} of its {} colliding geoms (meshes and other geoms rapier3d-mjcf cannot load, or geoms of child bodies, are not supported)", got.len(), o.geoms.len())));
            }
        }
        if obstacle_colliders.len() != scene.obstacles.len() {
            return Err(load_error(scene, "the static obstacles", format!("rapier built {} of {} (a mesh or another geom rapier3d-mjcf cannot load)", obstacle_colliders.len(), scene.obstacles.len())));
        }
        Ok(World {
            bodies,
            colliders,
            gravity: robot.gravity,
            robot: robot_part,
            objects: moving,
            roles,
            obstacle_labels,
            robot_colliders,
            object_colliders,
            obstacle_colliders,
            friction,
        })
    }
}
