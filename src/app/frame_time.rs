//! The frame-time readout of the status bar: CPU time per frame, as eframe measures it
//! (layout, tessellation and rendering of the previous frame, vsync excluded), plus the
//! time the workbench's own layout took in this frame.

use std::collections::VecDeque;
use std::time::Duration;

/// How many recent frames the readout summarises.
const WINDOW: usize = 120;

/// Rolling statistics of recent frame times, ms.
#[derive(Clone, Debug, Default)]
pub struct FrameTimes {
    cpu_ms: VecDeque<f32>,
    layout_ms: VecDeque<f32>,
    interval_ms: VecDeque<f32>,
    last_start: Option<std::time::Instant>,
}

/// A summary of the recent frames.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameSummary {
    /// Mean CPU time per frame, ms (eframe's `cpu_usage`).
    pub cpu_mean_ms: f32,
    /// Worst CPU time per frame in the window, ms.
    pub cpu_max_ms: f32,
    /// Mean time of the workbench's own layout, ms.
    pub layout_mean_ms: f32,
    /// Number of frames summarised.
    pub frames: usize,
    /// Median wall time between the starts of consecutive frames while the UI is
    /// repainting continuously, ms (includes rendering and presenting).
    pub interval_median_ms: f32,
}

impl FrameTimes {
    /// Record one frame: eframe's CPU time of the previous frame (None on the first
    /// frame and in tests), and this frame's layout time.
    pub fn record(&mut self, cpu_s: Option<f32>, layout: Duration) {
        let now = std::time::Instant::now();
        if let Some(t) = self.last_start.replace(now - layout) {
            let gap = (now - layout).saturating_duration_since(t).as_secs_f32() * 1000.0;
            // Pauses while nothing changes on screen are not frame times.
            if gap < 500.0 {
                push(&mut self.interval_ms, gap);
            }
        }
        if let Some(s) = cpu_s {
            push(&mut self.cpu_ms, s * 1000.0);
        }
        push(&mut self.layout_ms, layout.as_secs_f32() * 1000.0);
    }

    /// Mean and worst over the window; the layout time stands in for the CPU time when
    /// the integration does not report it (headless tests).
    pub fn summary(&self) -> FrameSummary {
        let source = if self.cpu_ms.is_empty() {
            &self.layout_ms
        } else {
            &self.cpu_ms
        };
        FrameSummary {
            cpu_mean_ms: mean(source),
            cpu_max_ms: source.iter().copied().fold(0.0, f32::max),
            layout_mean_ms: mean(&self.layout_ms),
            frames: source.len(),
            interval_median_ms: median(&self.interval_ms),
        }
    }
}

fn push(q: &mut VecDeque<f32>, v: f32) {
    if q.len() == WINDOW {
        q.pop_front();
    }
    q.push_back(v);
}

fn median(q: &VecDeque<f32>) -> f32 {
    let mut v: Vec<f32> = q.iter().copied().collect();
    v.sort_by(f32::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}

fn mean(q: &VecDeque<f32>) -> f32 {
    if q.is_empty() {
        0.0
    } else {
        q.iter().sum::<f32>() / q.len() as f32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn summarises_the_last_frames_only() {
        let mut t = FrameTimes::default();
        for _ in 0..WINDOW {
            t.record(Some(0.010), Duration::from_millis(1));
        }
        for _ in 0..WINDOW {
            t.record(Some(0.002), Duration::from_millis(1));
        }
        let s = t.summary();
        assert!((s.cpu_mean_ms - 2.0).abs() < 1e-4, "{s:?}");
        assert!((s.cpu_max_ms - 2.0).abs() < 1e-4);
        assert_eq!(s.frames, WINDOW);
    }

    #[test]
    fn falls_back_to_layout_time_without_integration_timing() {
        let mut t = FrameTimes::default();
        t.record(None, Duration::from_micros(1500));
        assert!((t.summary().cpu_mean_ms - 1.5).abs() < 1e-4);
    }
}
