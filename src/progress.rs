//! Progress reporting and cancellation: the stages a run goes through, and the throttled
//! reporter the stages call.

use crate::Error;
use std::ops::ControlFlow;
use std::time::{Duration, Instant};

/// A stage of the pipeline, in the order they run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Stage {
    /// Checking the coordinates and centring them.
    Validate,
    /// Building the spatial hash grid.
    Grid,
    /// Finding the k nearest neighbours of every point.
    Neighbours,
    /// Merging coincident and near-coincident points.
    Duplicates,
    /// Leaving out outliers and thinning overlapping scans (only with `Params::denoise`).
    Denoise,
    /// Growing the mesh from seed triangles.
    Growth,
    /// Closing small holes left by the front, inserting the points the mesh passes over, then
    /// flipping edges toward better angles.
    Holes,
    /// Orienting components and counting loops.
    Finish,
}

impl Stage {
    /// A short lowercase name, stable for scripts and the C ABI.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Validate => "validate",
            Stage::Grid => "grid",
            Stage::Neighbours => "neighbours",
            Stage::Duplicates => "duplicates",
            Stage::Denoise => "denoise",
            Stage::Growth => "growth",
            Stage::Holes => "holes",
            Stage::Finish => "finish",
        }
    }
}

/// Wraps the caller's callback: reports at most every `MIN_INTERVAL` unless forced, and turns a
/// `Break` into [`Error::Cancelled`].
pub(crate) struct Reporter<'a> {
    callback: &'a mut dyn FnMut(Stage, f32) -> ControlFlow<()>,
    last: Instant,
}

/// Calls closer together than this are dropped (the stages call far more often).
const MIN_INTERVAL: Duration = Duration::from_millis(20);

impl<'a> Reporter<'a> {
    pub(crate) fn new(callback: &'a mut dyn FnMut(Stage, f32) -> ControlFlow<()>) -> Self {
        Reporter {
            callback,
            last: Instant::now() - MIN_INTERVAL,
        }
    }

    /// Reports the start or the end of a stage; always calls through.
    pub(crate) fn force(&mut self, stage: Stage, fraction: f32) -> Result<(), Error> {
        self.last = Instant::now();
        match (self.callback)(stage, fraction.clamp(0.0, 1.0)) {
            ControlFlow::Continue(()) => Ok(()),
            ControlFlow::Break(()) => Err(Error::Cancelled),
        }
    }

    /// Reports progress inside a stage; throttled by time.
    pub(crate) fn tick(&mut self, stage: Stage, fraction: f32) -> Result<(), Error> {
        if self.last.elapsed() >= MIN_INTERVAL {
            self.force(stage, fraction)
        } else {
            Ok(())
        }
    }
}

/// What a long loop reports through: the caller's callback on the caller's thread, or only the
/// shared cancel flag on a worker thread.
pub(crate) trait Ticker {
    fn tick(&mut self, stage: Stage, fraction: f32) -> Result<(), Error>;
}

impl Ticker for Reporter<'_> {
    fn tick(&mut self, stage: Stage, fraction: f32) -> Result<(), Error> {
        Reporter::tick(self, stage, fraction)
    }
}

/// The ticker of work running on a worker thread: the caller's thread reports progress and
/// raises `cancel` when the callback asks to stop; the work checks it at every tick.
pub(crate) struct CancelFlag<'a>(pub &'a std::sync::atomic::AtomicBool);

impl Ticker for CancelFlag<'_> {
    fn tick(&mut self, _: Stage, _: f32) -> Result<(), Error> {
        if self.0.load(std::sync::atomic::Ordering::Relaxed) {
            Err(Error::Cancelled)
        } else {
            Ok(())
        }
    }
}
