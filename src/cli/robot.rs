//! `nudge robot import`: a URDF pusher -> a nudge robot include and its actuators file.

use super::Outcome;
use clap::{Args, Subcommand};
use nudge::robot::{self, ImportSettings};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct RobotArgs {
    #[command(subcommand)]
    pub command: RobotCommand,
}

#[derive(Subcommand, Debug)]
pub enum RobotCommand {
    /// Turn a URDF pusher into a nudge robot: NAME.xml (body `robot`) and NAME.actuators.xml.
    Import(ImportArgs),
}

#[derive(Args, Debug)]
pub struct ImportArgs {
    /// The URDF file.
    pub urdf: PathBuf,
    /// The robot include to write (NAME.xml); the actuators go to NAME.actuators.xml beside it.
    #[arg(long)]
    pub out: PathBuf,
    /// Velocity limits vx,vy,vyaw (m/s, m/s, rad/s): the actuators' ctrlrange.
    #[arg(long, value_name = "VX,VY,VYAW", default_value = "0.6,0.6,1.4")]
    pub velocity: String,
    /// Velocity actuator gains for x, y, yaw.
    #[arg(long, value_name = "KX,KY,KYAW", default_value = "40,40,0.3")]
    pub kv: String,
    /// Actuator force limits for x, y, yaw (N, N, N m; symmetric).
    #[arg(long, value_name = "FX,FY,FYAW", default_value = "6,6,0.2")]
    pub force_range: String,
    /// Damping of the joints robot_x, robot_y, robot_yaw.
    #[arg(long, value_name = "DX,DY,DYAW", default_value = "0.5,0.5,0.01")]
    pub damping: String,
    /// Friction of the robot's geoms: sliding, or sliding,torsional,rolling.
    #[arg(long, value_name = "MU[,T,R]", default_value = "0.6,0.005,0.0001")]
    pub friction: String,
    /// contype = conaffinity of the robot's geoms (even: never the floor's bit 1; with bit 2).
    #[arg(long, default_value_t = 2)]
    pub contact_bits: i32,
    /// Height of the body frame above the floor, m (default: the lowest collision point 1 cm up).
    #[arg(long, allow_hyphen_values = true)]
    pub height: Option<f64>,
    /// Where package://NAME/ points (repeatable); else ROS_PACKAGE_PATH, else a folder NAME
    /// above the URDF.
    #[arg(long = "package", value_name = "NAME=DIR")]
    pub packages: Vec<String>,
}

pub fn run(args: RobotArgs) -> Result<Outcome, nudge::Error> {
    match args.command {
        RobotCommand::Import(a) => import(a),
    }
}

fn triple(flag: &str, text: &str) -> Result<[f64; 3], nudge::Error> {
    let v: Vec<f64> = text.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| nudge::Error::Usage(format!("--{flag} '{text}': expected three numbers A,B,C")))?;
    <[f64; 3]>::try_from(v).map_err(|_| nudge::Error::Usage(format!("--{flag} '{text}': expected three numbers A,B,C")))
}

/// The command line as written into the generated files' headers.
fn command_line(a: &ImportArgs) -> String {
    let mut c = format!("nudge robot import {} --out {}", a.urdf.display(), a.out.display());
    let d = ImportArgs { urdf: PathBuf::new(), out: PathBuf::new(), velocity: "0.6,0.6,1.4".into(), kv: "40,40,0.3".into(), force_range: "6,6,0.2".into(), damping: "0.5,0.5,0.01".into(), friction: "0.6,0.005,0.0001".into(), contact_bits: 2, height: None, packages: vec![] };
    for (flag, value, default) in [("velocity", &a.velocity, &d.velocity), ("kv", &a.kv, &d.kv), ("force-range", &a.force_range, &d.force_range), ("damping", &a.damping, &d.damping), ("friction", &a.friction, &d.friction)] {
        if value != default {
            c += &format!(" --{flag} {value}");
        }
    }
    if a.contact_bits != 2 {
        c += &format!(" --contact-bits {}", a.contact_bits);
    }
    if let Some(h) = a.height {
        c += &format!(" --height {h}");
    }
    for p in &a.packages {
        c += &format!(" --package {p}");
    }
    c
}

fn import(a: ImportArgs) -> Result<Outcome, nudge::Error> {
    let friction = {
        let v: Vec<f64> = a.friction.split(',').map(|x| x.trim().parse::<f64>()).collect::<Result<_, _>>().map_err(|_| nudge::Error::Usage(format!("--friction '{}': expected MU or MU,TORSIONAL,ROLLING", a.friction)))?;
        match v.as_slice() {
            [mu] => [*mu, 0.005, 0.0001],
            [mu, t, r] => [*mu, *t, *r],
            _ => return Err(nudge::Error::Usage(format!("--friction '{}': expected MU or MU,TORSIONAL,ROLLING", a.friction))),
        }
    };
    let settings = ImportSettings {
        velocity: triple("velocity", &a.velocity)?,
        kv: triple("kv", &a.kv)?,
        force: triple("force-range", &a.force_range)?,
        damping: triple("damping", &a.damping)?,
        friction,
        contact_bits: a.contact_bits,
        height: a.height,
    };
    robot::writer::check_settings(&settings).map_err(nudge::Error::Usage)?;
    let mut packages = Vec::new();
    for p in &a.packages {
        let (name, dir) = p.split_once('=').filter(|(n, d)| !n.is_empty() && !d.is_empty()).ok_or_else(|| nudge::Error::Usage(format!("--package '{p}': expected NAME=DIR")))?;
        if !std::path::Path::new(dir).is_dir() {
            return Err(nudge::Error::Usage(format!("--package '{p}': {dir} is not a folder")));
        }
        packages.push((name.to_string(), PathBuf::from(dir)));
    }
    nudge::files::check_output(&a.out, &[(&a.urdf, "URDF")])?;
    if a.out.extension().is_none_or(|e| e != "xml") {
        return Err(nudge::Error::Usage(format!("--out {}: the robot include is an .xml file (its actuators go beside it, NAME.actuators.xml)", a.out.display())));
    }
    let actuators = robot::writer::actuators_path(&a.out);
    nudge::files::check_output(&actuators, &[(&a.urdf, "URDF")])?;

    let rigid = robot::urdf::read(&a.urdf, &packages)?;
    let written = robot::writer::write(&rigid, &a.urdf, &settings, &command_line(&a), &a.out)?;
    let r = &written.scene_robot;
    let kinds = {
        let mut counts: Vec<(&str, usize)> = Vec::new();
        for g in &rigid.geoms {
            match counts.iter_mut().find(|(k, _)| *k == g.shape.mujoco_type()) {
                Some(c) => c.1 += 1,
                None => counts.push((g.shape.mujoco_type(), 1)),
            }
        }
        counts.iter().map(|(k, n)| format!("{n} {k}")).collect::<Vec<_>>().join(", ")
    };
    outln!(
        "wrote {} and {}: robot '{}', {} link(s) merged into body 'robot', collision geoms {kinds}, {:.4} kg, footprint {:.3} x {:.3} m, push face at x = {:.4} m, height {:.4} m",
        written.robot.display(),
        written.actuators.display(),
        rigid.name,
        rigid.links.len(),
        written.mass,
        2.0 * r.half_extents[0],
        2.0 * r.half_extents[1],
        r.push_face,
        written.height
    );
    outln!(
        "include it {}; the actuators after <worldbody>",
        if written.top_level { "at the top level of a scene (it brings mesh assets and its own <worldbody>)" } else { "inside <worldbody>" }
    );
    for n in &rigid.notes {
        outln!("note: {n}");
    }
    Ok(Outcome::Success)
}
