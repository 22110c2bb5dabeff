//! Where the step's parallel loops run: a simulation's own rayon thread pool (behind
//! the `parallel` feature), or serially below the size where threads stop paying.
//!
//! Every parallel loop treats each element (a pair, a grain) on its own and writes only
//! that element, so the results do not depend on how the loop is cut or on the thread
//! count.

use crate::error::DeemError;

/// Scenes with less work per step than this step serially even with a pool: below it
/// waking the threads for the step's loops costs more than the work they share. The
/// work is counted in disks, an ellipse weighing [`ELLIPSE_WORK`] disks
/// ([`crossover`]).
///
/// Measured with the parallel path forced at every size (`benches/step.rs`, 2-core VM,
/// idle, 12 Dec 2026, five parallel loops a step), 2 threads against 1: ellipse piles
/// 1.05x at 500 grains and 1.33x at 1,000 and 2,000; disk piles 0.8-1.1x from 500 to
/// 2,000 and 1.34x at 5,000. In disks of work both reach about 1.05x near 2,000 and
/// 1.33x near 4,000-5,000, hence the weight and this value. With three loops a step
/// (idle, 12 Dec 2026, 11:14-11:37 UTC): 500 ellipses 1.49x (the bench's pile, 433 →
/// 291 ns per particle-step) and model A 1.49x (491 → 330 ns), 5,000 disks 1.60x.
pub const CROSSOVER: usize = 2000;

/// What an ellipse weighs against a disk in the work of a step: an ellipse pair that
/// touches costs about 19x a disk pair (147 against 7.6 ns, README "Speed"), but a pile's
/// step, its grain loops and idle pairs included, costs 4.2-4.7x a disk pile's.
pub const ELLIPSE_WORK: usize = 4;

/// The grain count from which a scene of `disks` disks and `ellipses` ellipses steps in
/// parallel: [`CROSSOVER`] disks, [`CROSSOVER`] / [`ELLIPSE_WORK`] ellipses, in between
/// for a mix (its work per grain interpolated).
pub fn crossover(disks: usize, ellipses: usize) -> usize {
    let work = disks + ELLIPSE_WORK * ellipses;
    if work == 0 {
        return CROSSOVER;
    }
    (CROSSOVER * (disks + ellipses)).div_ceil(work)
}

/// The smallest chunk a parallel loop hands to a thread.
const MIN_CHUNK: usize = 128;

/// A simulation's executor: serial, or a local thread pool.
#[derive(Debug)]
pub struct Executor {
    #[cfg(feature = "parallel")]
    pool: Option<rayon::ThreadPool>,
    /// Scenes with fewer grains step serially.
    crossover: usize,
}

impl Executor {
    /// `threads` workers (`None`: rayon's default, which honours `RAYON_NUM_THREADS`
    /// and otherwise uses every core). One thread, or a build without the `parallel`
    /// feature, runs serially. Scenes from [`CROSSOVER`] grains use the threads (see
    /// [`Executor::with_crossover`]).
    pub fn new(threads: Option<usize>) -> Result<Self, DeemError> {
        if threads == Some(0) {
            return Err(DeemError::invalid("threads", "must be >= 1", 0));
        }
        #[cfg(feature = "parallel")]
        {
            let pool = if threads == Some(1) {
                None
            } else {
                let pool = rayon::ThreadPoolBuilder::new()
                    .num_threads(threads.unwrap_or(0))
                    .build()
                    .map_err(|e| {
                        DeemError::InvalidInput(format!("threads: cannot start the pool: {e}"))
                    })?;
                (pool.current_num_threads() > 1).then_some(pool)
            };
            Ok(Executor {
                pool,
                crossover: CROSSOVER,
            })
        }
        #[cfg(not(feature = "parallel"))]
        {
            let _ = threads;
            Ok(Executor {
                crossover: CROSSOVER,
            })
        }
    }

    /// The executor with scenes from `grains` grains using the threads (for a scene,
    /// [`crossover`] of its shapes).
    pub fn with_crossover(self, grains: usize) -> Self {
        Executor {
            crossover: grains,
            ..self
        }
    }

    /// An executor that runs everything on the calling thread.
    pub fn serial() -> Self {
        Executor {
            #[cfg(feature = "parallel")]
            pool: None,
            crossover: CROSSOVER,
        }
    }

    /// The grain count from which scenes use the threads.
    pub fn crossover(&self) -> usize {
        self.crossover
    }

    /// The number of threads the loops use.
    pub fn threads(&self) -> usize {
        #[cfg(feature = "parallel")]
        if let Some(pool) = &self.pool {
            return pool.current_num_threads();
        }
        1
    }

    /// The pool, when a scene of `grains` grains should use it.
    #[cfg(feature = "parallel")]
    pub fn pool(&self, grains: usize) -> Option<&rayon::ThreadPool> {
        self.pool.as_ref().filter(|_| grains >= self.crossover)
    }

    /// Runs `f` inside the pool when a scene of `grains` grains uses it (so that the
    /// loops of a step wake the threads once), else on this thread.
    pub fn install<R: Send>(&self, grains: usize, f: impl FnOnce() -> R + Send) -> R {
        #[cfg(feature = "parallel")]
        if let Some(pool) = self.pool(grains) {
            return pool.install(f);
        }
        let _ = grains;
        f()
    }

    /// The chunk length for a parallel loop over `len` elements of a scene of `grains`
    /// grains, or `None` to run it serially.
    pub fn chunk(&self, grains: usize, len: usize) -> Option<usize> {
        let threads = self.threads();
        (threads > 1 && grains >= self.crossover && len >= 2 * MIN_CHUNK)
            .then(|| len.div_ceil(8 * threads).max(MIN_CHUNK))
    }
}

/// `chunked!(exec, grains, (s1, s2, ...), |base, c1: T1, c2: T2, ...| body, reduce)`: runs `body`
/// over the mutable slices `s1, s2, ...` (all of one length), cut into chunks `c1, c2,
/// ...` whose first element is element `base` of the slices, and folds the chunks'
/// results with `reduce` in chunk order. In parallel on the executor's pool (see
/// [`Executor::chunk`]), else one call on the whole slices. The body must treat each
/// element on its own (and `reduce` be associative), so that the result is the same
/// however the slices are cut.
macro_rules! chunked {
    ($exec:expr, $grains:expr, ($($s:expr),+ $(,)?), |$base:ident, $($c:ident: $t:ty),+| $body:expr, $reduce:expr) => {{
        let body = |$base: usize, $($c: &mut [$t]),+| $body;
        let ($($c,)+) = ($(&mut $s[..],)+);
        let len = $crate::parallel::first_len!($($c),+);
        match $exec.chunk($grains, len) {
            #[cfg(feature = "parallel")]
            Some(size) => {
                use rayon::prelude::*;
                let pool = $exec.pool($grains).expect("a chunk size implies a pool");
                pool.install(|| {
                    ($($c.par_chunks_mut(size),)+)
                        .into_par_iter()
                        .enumerate()
                        .map(|(k, ($($c,)+))| body(k * size, $($c),+))
                        .reduce_with($reduce)
                        .expect("at least one chunk")
                })
            }
            _ => body(0, $($c),+),
        }
    }};
}

/// The length of the first of a list of slices (a helper of `chunked!`).
macro_rules! first_len {
    ($first:ident $(, $rest:ident)*) => {
        $first.len()
    };
}

pub(crate) use chunked;
pub(crate) use first_len;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_crossover_weighs_ellipses() {
        assert_eq!(crossover(10, 0), CROSSOVER);
        assert_eq!(crossover(0, 10), CROSSOVER / ELLIPSE_WORK);
        assert_eq!(crossover(0, 0), CROSSOVER);
        // Half and half: 2.5 disks of work per grain.
        assert_eq!(crossover(50, 50), (2 * CROSSOVER).div_ceil(5));
    }
}
