//! The fixed-step clock of the piloted loop (pure: the caller passes the wall time).
//!
//! Each frame the loop tells the clock how much wall time passed; the clock adds it, times the
//! time scale, to an accumulator and answers how many fixed physics steps to run. The physics
//! therefore keeps real time however slowly frames are drawn, as long as a step costs less
//! than its `dt` of wall time. A frame that took very long (a window drag, a debugger) adds at
//! most `max_catch_up_s`: the rest is dropped and counted, so the loop never spirals into
//! ever-longer catch-up frames.

/// Fixed-step accumulator with pause, time scale and a catch-up limit.
#[derive(Debug, Clone, PartialEq)]
pub struct FixedStepClock {
    dt: f64,
    max_catch_up_s: f64,
    accumulator: f64,
    time_scale: f64,
    paused: bool,
    dropped_s: f64,
    steps: u64,
}

/// Slowest and fastest time scale accepted.
pub const TIME_SCALE_RANGE: (f64, f64) = (1.0 / 16.0, 4.0);

impl FixedStepClock {
    /// A clock of step `dt` (s) that adds at most `max_catch_up_s` of simulated time per
    /// frame. Both must be positive and finite (the caller validates user input).
    pub fn new(dt: f64, max_catch_up_s: f64) -> Self {
        debug_assert!(dt > 0.0 && max_catch_up_s >= dt);
        Self {
            dt,
            max_catch_up_s,
            accumulator: 0.0,
            time_scale: 1.0,
            paused: false,
            dropped_s: 0.0,
            steps: 0,
        }
    }

    /// The step (s).
    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Advances by `wall_elapsed_s` of wall time; returns how many physics steps to run now.
    /// Negative or non-finite elapsed times count as zero.
    pub fn advance(&mut self, wall_elapsed_s: f64) -> usize {
        if self.paused {
            return 0;
        }
        let wall = if wall_elapsed_s.is_finite() {
            wall_elapsed_s.max(0.0)
        } else {
            0.0
        };
        let mut add = wall * self.time_scale;
        if add > self.max_catch_up_s {
            self.dropped_s += add - self.max_catch_up_s;
            add = self.max_catch_up_s;
        }
        self.accumulator += add;
        let n = (self.accumulator / self.dt).floor();
        self.accumulator -= n * self.dt;
        self.steps += n as u64;
        n as usize
    }

    /// Fraction (0–1) of a step left in the accumulator (for interpolating the drawn pose).
    pub fn alpha(&self) -> f64 {
        (self.accumulator / self.dt).clamp(0.0, 1.0)
    }

    /// Pauses or resumes; a pause discards the partial step.
    pub fn set_paused(&mut self, paused: bool) {
        self.paused = paused;
        if paused {
            self.accumulator = 0.0;
        }
    }

    /// Whether paused.
    pub fn paused(&self) -> bool {
        self.paused
    }

    /// Sets the time scale (simulated seconds per wall second), clamped to
    /// [`TIME_SCALE_RANGE`]; returns the value used.
    pub fn set_time_scale(&mut self, scale: f64) -> f64 {
        self.time_scale = if scale.is_finite() {
            scale.clamp(TIME_SCALE_RANGE.0, TIME_SCALE_RANGE.1)
        } else {
            1.0
        };
        self.time_scale
    }

    /// The time scale.
    pub fn time_scale(&self) -> f64 {
        self.time_scale
    }

    /// Simulated time dropped by the catch-up limit so far (s).
    pub fn dropped_s(&self) -> f64 {
        self.dropped_s
    }

    /// Steps handed out so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// A one-line throughput report after `frames` frames in `wall` seconds of wall time
    /// (`fly --bench`).
    pub fn bench_summary(&self, frames: u64, wall: f64) -> String {
        let steps = self.steps;
        format!(
            "fly: {frames} frames in {wall:.2} s = {:.1} frames/s; {steps} physics steps = {:.0} steps/s ({:.2}x real time at {} steps/s); {:.2} s of catch-up dropped",
            frames as f64 / wall,
            steps as f64 / wall,
            steps as f64 * self.dt / wall,
            (1.0 / self.dt).round() as u32,
            self.dropped_s
        )
    }

    /// Restarts the accumulator and counters (after a reset to the start).
    pub fn reset(&mut self) {
        self.accumulator = 0.0;
        self.dropped_s = 0.0;
        self.steps = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 1.0 / 256.0;

    #[test]
    fn keeps_real_time_at_any_frame_rate() {
        for fps in [7.0, 24.0, 60.0, 144.0] {
            let mut c = FixedStepClock::new(DT, 0.25);
            let frames = (10.0 * fps) as usize;
            let steps: usize = (0..frames).map(|_| c.advance(1.0 / fps)).sum();
            // 10 s of wall time = 2560 steps, less at most the partial step left over.
            assert!((2559..=2560).contains(&steps), "{fps} fps: {steps} steps");
            assert_eq!(c.dropped_s(), 0.0);
        }
    }

    #[test]
    fn a_long_frame_is_capped_and_counted() {
        let mut c = FixedStepClock::new(DT, 0.25);
        assert_eq!(c.advance(2.0), 64, "0.25 s of steps, not 2 s");
        assert!((c.dropped_s() - 1.75).abs() < 1e-12);
        // And the next frames are normal again: no spiral.
        assert_eq!(c.advance(1.0 / 64.0), 4);
    }

    #[test]
    fn pause_and_time_scale() {
        let mut c = FixedStepClock::new(DT, 0.25);
        c.set_paused(true);
        assert_eq!(c.advance(1.0), 0);
        assert!(c.paused());
        c.set_paused(false);
        assert_eq!(c.set_time_scale(0.5), 0.5);
        let steps: usize = (0..60).map(|_| c.advance(1.0 / 60.0)).sum();
        assert!((127..=128).contains(&steps), "{steps}");
        assert_eq!(c.set_time_scale(100.0), TIME_SCALE_RANGE.1);
        assert_eq!(c.set_time_scale(f64::NAN), 1.0);
        // Bad wall times add nothing.
        assert_eq!(c.advance(f64::NAN), 0);
        assert_eq!(c.advance(-1.0), 0);
        assert!(c.alpha() >= 0.0 && c.alpha() <= 1.0);
    }
}
