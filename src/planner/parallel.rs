//! One planning problem on several cores, with the plan the same for every thread count.
//!
//! Iteration j draws from a random stream of its own (ChaCha8 from the seed, on stream
//! 1 + j), so what it does depends only on that stream and on the tree it reads. The threads
//! run iterations ahead of time (at most [`AHEAD_PER_THREAD`] per thread ahead of the next one to be added),
//! each against the tree as it stands when it starts, and the calling thread adds them to the
//! tree strictly in order. Before adding iteration j it checks whether the nodes added since j
//! read the tree would have changed j's choices (a nearer slice, or a nearer node in the chosen
//! slice: [`Read::stale`]); if so, it runs j again against the tree as it is now. So the
//! tree grows exactly as it would if one thread ran the iterations one after the other: the same
//! seed gives the same plan whatever the number of threads (two or more; one thread runs the
//! plain search, on a single stream), on any machine and under any load.
//!
//! Only the work of the iterations that are added counts in the step counters and statistics
//! (an iteration run again counts once, as it ran the last time; iterations run ahead and then
//! not needed count nothing), so those do not depend on timing either.

use super::context::{Explorer, Extension, Progress, Read, Search, Stale};
use super::tree::Tree;
use super::{hybrid_rrt, slice_rrt, Algorithm};
use crate::physics::StepCounters;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::sync::{Condvar, Mutex, RwLock};

/// How many iterations per thread may run ahead of the next one to be added. A wider window
/// keeps the threads busy while the calling thread adds (and reruns) in order; a narrower one
/// runs fewer iterations against a stale tree, which then run again. Measured on slalom, seeds
/// 1-10, two threads (BENCHMARKS.md §9, "One search on several cores"): 2 left the helper
/// waiting 15 % of the time, 4 next to never, and 4 gave the best speed-up of 1, 2, 3, 4 and 6.
/// It changes only the speed: the plan is the same for any window.
pub(crate) const AHEAD_PER_THREAD: u64 = 4;

/// The random stream of iteration `index` of a parallel search: ChaCha8 from the seed, on
/// stream `index + 1` (stream 0 is the search's own, which shortcutting goes on using).
pub(crate) fn iteration_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index.wrapping_add(1));
    rng
}

/// The counts an iteration adds to the search's statistics.
#[derive(Clone, Copy, Default)]
struct Counts {
    steps: StepCounters,
    invalid_propagations: u64,
    generator_queries: u64,
    generator_samples: u64,
    policy_queries: u64,
}

impl Counts {
    fn of(ex: &Explorer) -> Counts {
        let s = &ex.stats;
        Counts { steps: ex.sim.counters(), invalid_propagations: s.invalid_propagations, generator_queries: s.generator_queries, generator_samples: s.generator_samples, policy_queries: s.policy_queries }
    }

    fn since(&self, before: &Counts) -> Counts {
        let (a, b) = (&self.steps, &before.steps);
        Counts {
            steps: StepCounters { propagations: a.propagations - b.propagations, mj_steps: a.mj_steps - b.mj_steps, settle_steps: a.settle_steps - b.settle_steps, collision_queries: a.collision_queries - b.collision_queries },
            invalid_propagations: self.invalid_propagations - before.invalid_propagations,
            generator_queries: self.generator_queries - before.generator_queries,
            generator_samples: self.generator_samples - before.generator_samples,
            policy_queries: self.policy_queries - before.policy_queries,
        }
    }

    fn add(&mut self, o: &Counts) {
        self.steps.propagations += o.steps.propagations;
        self.steps.mj_steps += o.steps.mj_steps;
        self.steps.settle_steps += o.steps.settle_steps;
        self.steps.collision_queries += o.steps.collision_queries;
        self.invalid_propagations += o.invalid_propagations;
        self.generator_queries += o.generator_queries;
        self.generator_samples += o.generator_samples;
        self.policy_queries += o.policy_queries;
    }

    /// Writes `base + self` into the explorer's counters and statistics.
    fn apply(&self, base: &Counts, ex: &mut Explorer) {
        let mut total = *base;
        total.add(self);
        ex.sim.set_counters(total.steps);
        ex.stats.invalid_propagations = total.invalid_propagations;
        ex.stats.generator_queries = total.generator_queries;
        ex.stats.generator_samples = total.generator_samples;
        ex.stats.policy_queries = total.policy_queries;
    }
}

/// An iteration run, not yet added.
struct Done {
    extension: Extension,
    read: Read,
    counts: Counts,
}

/// Iteration `index` on `ex` against the tree behind `tree` (read-locked only while the
/// iteration reads it; its propagations run unlocked).
fn run(algorithm: Algorithm, ex: &mut Explorer, tree: &RwLock<Tree>, seed: u64, index: u64) -> Done {
    let before = Counts::of(ex);
    ex.rng = iteration_rng(seed, index);
    let (extension, read) = match algorithm {
        Algorithm::SliceRrt => {
            let choice = slice_rrt::choose(ex, &tree.read().unwrap_or_else(|e| e.into_inner()));
            let read = choice.read.clone();
            (slice_rrt::extend(ex, choice), read)
        }
        Algorithm::HybridRrt | Algorithm::Rrt => {
            let p = if algorithm == Algorithm::HybridRrt { 1.0 - ex.params.action_noise } else { 0.0 };
            let choice = hybrid_rrt::choose(ex, &tree.read().unwrap_or_else(|e| e.into_inner()));
            let read = choice.read.clone();
            (hybrid_rrt::extend(ex, choice, p), read)
        }
    };
    Done { extension, read, counts: Counts::of(ex).since(&before) }
}

/// What the threads share: iterations handed out, iterations run and not yet added, and
/// whether to stop.
struct Schedule {
    next_claim: u64,
    next_commit: u64,
    limit: u64,
    stop: bool,
    done: BTreeMap<u64, Done>,
    /// Iterations run on all threads (ahead of time and again included).
    runs: u64,
}

fn lock(m: &Mutex<Schedule>) -> std::sync::MutexGuard<'_, Schedule> {
    m.lock().unwrap_or_else(|e| e.into_inner())
}

/// [`super::search_loop`] with `helpers` running iterations ahead beside the search's own
/// explorer.
pub(crate) fn search_loop(algorithm: Algorithm, search: &mut Search, helpers: &mut [Explorer], seed: u64, progress: &mut dyn Progress) {
    let ahead = AHEAD_PER_THREAD * (helpers.len() as u64 + 1);
    let own_rng = search.rng.clone();
    let base = Counts::of(&search.ex);
    let mut committed = Counts::default();
    let placeholder = search.fresh_tree();
    let tree = RwLock::new(std::mem::replace(&mut search.tree, placeholder));
    let schedule = Mutex::new(Schedule { next_claim: 0, next_commit: 0, limit: search.params.iterations, stop: false, done: BTreeMap::new(), runs: 0 });
    let changed = Condvar::new();
    std::thread::scope(|scope| {
        for helper in helpers.iter_mut() {
            let (tree, schedule, changed) = (&tree, &schedule, &changed);
            scope.spawn(move || loop {
                let index = {
                    let mut s = lock(schedule);
                    while !s.stop && (s.next_claim >= s.limit || s.next_claim >= s.next_commit + ahead) {
                        s = changed.wait(s).unwrap_or_else(|e| e.into_inner());
                    }
                    if s.stop {
                        break;
                    }
                    s.next_claim += 1;
                    s.next_claim - 1
                };
                let done = run(algorithm, helper, tree, seed, index);
                let mut s = lock(schedule);
                s.done.insert(index, done);
                s.runs += 1;
                drop(s);
                changed.notify_all();
            });
        }
        let mut j = 0;
        while !search.should_stop(j) {
            // Iteration j: run already, or run it here (exactly: everything before it is in).
            let ready = {
                let mut s = lock(&schedule);
                loop {
                    if let Some(d) = s.done.remove(&j) {
                        break Some(d);
                    }
                    if s.next_claim == j {
                        s.next_claim += 1;
                        break None;
                    }
                    // j runs on a helper: run one ahead meanwhile, or wait for it.
                    if s.next_claim < s.limit && s.next_claim < s.next_commit + ahead {
                        let k = s.next_claim;
                        s.next_claim += 1;
                        drop(s);
                        let d = run(algorithm, &mut search.ex, &tree, seed, k);
                        s = lock(&schedule);
                        s.done.insert(k, d);
                        s.runs += 1;
                        continue;
                    }
                    s = changed.wait(s).unwrap_or_else(|e| e.into_inner());
                }
            };
            let stale = ready.as_ref().and_then(|d| d.read.stale(&tree.read().unwrap_or_else(|e| e.into_inner())));
            let done = match ready {
                Some(d) if stale.is_none() => d,
                ahead_of_time => {
                    search.stats.parallel_reruns += u64::from(ahead_of_time.is_some());
                    search.stats.parallel_reruns_nearer_slice += u64::from(stale == Some(Stale::NearerSlice));
                    lock(&schedule).runs += 1;
                    run(algorithm, &mut search.ex, &tree, seed, j)
                }
            };
            committed.add(&done.counts);
            committed.apply(&base, &mut search.ex);
            {
                let mut t = tree.write().unwrap_or_else(|e| e.into_inner());
                std::mem::swap(&mut search.tree, &mut *t);
                search.commit(done.extension);
                search.found_at(j);
                search.report(j, progress);
                std::mem::swap(&mut search.tree, &mut *t);
            }
            j += 1;
            lock(&schedule).next_commit = j;
            changed.notify_all();
        }
        lock(&schedule).stop = true;
        changed.notify_all();
    });
    search.stats.parallel_runs += schedule.into_inner().unwrap_or_else(|e| e.into_inner()).runs;
    search.tree = tree.into_inner().unwrap_or_else(|e| e.into_inner());
    committed.apply(&base, &mut search.ex);
    search.rng = own_rng;
    for helper in helpers.iter_mut() {
        merge_times(&mut search.stats, &mut helper.stats);
    }
}

/// Adds a helper's time figures into the search's statistics (CPU seconds over the threads,
/// not wall-clock); its counts are in the search's already, for the iterations that were added.
fn merge_times(total: &mut super::Stats, helper: &mut super::Stats) {
    let h = std::mem::take(helper);
    total.physics_time_s += h.physics_time_s;
    total.generator_time_s += h.generator_time_s;
    total.policy_time_s += h.policy_time_s;
    total.tree_time_s += h.tree_time_s;
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng;

    #[test]
    fn iteration_streams_are_fixed_and_distinct() {
        let draw = |seed, index| iteration_rng(seed, index).gen::<u64>();
        assert_eq!(draw(1, 0), draw(1, 0));
        assert_ne!(draw(1, 0), draw(1, 1));
        assert_ne!(draw(1, 0), draw(2, 0));
        // Stream 0 stays the search's own.
        assert_ne!(draw(1, 0), ChaCha8Rng::seed_from_u64(1).gen::<u64>());
    }
}
