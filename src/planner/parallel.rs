//! One planning problem on several cores, deterministically.
//!
//! The search runs in batches. A batch is `threads × parallel_batch` iterations that all read
//! the tree as it stands. Each iteration has its own random stream, made from the seed and the
//! iteration's index. The threads take iterations as they come free, and then the batch is
//! added to the tree in index order, stopping at the first node that reaches the goal. An
//! iteration's result depends only on the tree it read and its stream, not on the thread
//! that ran it or when. So the same (seed, threads) gives the same plan on any machine and
//! under any load.
//!
//! It is not the plan one thread gives: iterations in one batch do not see each other's nodes.
//! Every iteration of a batch runs to its end, also after one of them has found the goal, so
//! that the step counts (and the plan's statistics) do not depend on timing.

use super::context::{Explorer, Extension, Progress, Search};
use super::Algorithm;
use crate::physics::StepCounters;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// The random stream of iteration `index` of a parallel search: ChaCha8 from the seed, on
/// stream `index + 1` (stream 0 is the search's own, which shortcutting goes on using).
pub(crate) fn iteration_rng(seed: u64, index: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(index.wrapping_add(1));
    rng
}

/// [`super::search_loop`] with `helpers` exploring beside the search's own explorer.
pub(crate) fn search_loop(algorithm: Algorithm, search: &mut Search, helpers: &mut [Explorer], seed: u64, progress: &mut dyn Progress) {
    let threads = helpers.len() + 1;
    let per_batch = threads as u64 * search.params.parallel_batch as u64;
    let own_rng = search.rng.clone();
    let mut merged: Vec<StepCounters> = helpers.iter().map(|h| h.sim.counters).collect();
    let mut j = 0;
    while !search.should_stop(j) {
        let size = per_batch.min(search.params.iterations - j) as usize;
        let t = std::time::Instant::now();
        let (extensions, busy) = explore_batch(algorithm, search, helpers, seed, j, size);
        search.stats.parallel_wall_s += t.elapsed().as_secs_f64();
        search.stats.parallel_busy_s += busy;
        // The helpers' steps count as the search's own, so that step limits, budgets and the
        // statistics see all of them.
        for (helper, seen) in helpers.iter().zip(merged.iter_mut()) {
            add_counters(&mut search.sim.counters, &helper.sim.counters, seen);
            *seen = helper.sim.counters;
        }
        for extension in extensions {
            search.commit(extension);
            search.found_at(j);
            search.report(j, progress);
            j += 1;
            if search.solution.is_some() {
                break;
            }
        }
    }
    search.rng = own_rng;
    for helper in helpers.iter_mut() {
        merge_stats(&mut search.stats, &mut helper.stats);
    }
}

/// Iterations `first..first + size` against the search's tree, on the search's explorer and
/// the helpers: their extensions in index order, and the seconds the threads spent on them.
fn explore_batch(algorithm: Algorithm, search: &mut Search, helpers: &mut [Explorer], seed: u64, first: u64, size: usize) -> (Vec<Extension>, f64) {
    let next = AtomicUsize::new(0);
    let slots: Vec<Mutex<Option<(Extension, f64)>>> = (0..size).map(|_| Mutex::new(None)).collect();
    let tree = &search.tree;
    let work = |ex: &mut Explorer| loop {
        let k = next.fetch_add(1, Ordering::Relaxed);
        if k >= size {
            break;
        }
        let t = std::time::Instant::now();
        ex.rng = iteration_rng(seed, first + k as u64);
        let extension = super::explore(algorithm, ex, tree);
        *slots[k].lock().unwrap_or_else(|e| e.into_inner()) = Some((extension, t.elapsed().as_secs_f64()));
    };
    std::thread::scope(|scope| {
        for helper in helpers.iter_mut() {
            scope.spawn(|| work(helper));
        }
        work(&mut search.ex);
    });
    let done: Vec<(Extension, f64)> = slots.into_iter().map(|slot| slot.into_inner().unwrap_or_else(|e| e.into_inner()).expect("every iteration of a batch runs")).collect();
    let busy = done.iter().map(|(_, s)| s).sum();
    (done.into_iter().map(|(e, _)| e).collect(), busy)
}

/// Adds what `now` counted since `seen` to `total`.
fn add_counters(total: &mut StepCounters, now: &StepCounters, seen: &StepCounters) {
    total.propagations += now.propagations - seen.propagations;
    total.mj_steps += now.mj_steps - seen.mj_steps;
    total.settle_steps += now.settle_steps - seen.settle_steps;
    total.collision_queries += now.collision_queries - seen.collision_queries;
}

/// Moves a helper's guidance and physics counts and times into the search's statistics (the
/// times add up over threads: CPU seconds, not wall-clock).
fn merge_stats(total: &mut super::Stats, helper: &mut super::Stats) {
    let h = std::mem::take(helper);
    total.invalid_propagations += h.invalid_propagations;
    total.physics_time_s += h.physics_time_s;
    total.generator_time_s += h.generator_time_s;
    total.policy_time_s += h.policy_time_s;
    total.generator_queries += h.generator_queries;
    total.generator_samples += h.generator_samples;
    total.policy_queries += h.policy_queries;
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
