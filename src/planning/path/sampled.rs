//! A path tabulated at a fixed rate, so a planner's millions of queries are a lookup and a lerp.

use glam::Vec2;

use super::Path;

/// Positions and tangents of a path at a fixed rate, linearly interpolated between samples.
#[derive(Clone, Debug)]
pub struct SampledPath {
    start_s: f32,
    rate_hz: f32,
    positions: Vec<Vec2>,
    tangents: Vec<Vec2>,
}

impl SampledPath {
    /// Tabulates `path` at `rate_hz` over its duration.
    pub fn new(path: &Path, rate_hz: f32) -> Self {
        let rate_hz = rate_hz.max(1.0);
        let count = (path.duration_s() * rate_hz).ceil() as usize + 1;
        let (mut positions, mut tangents) = (Vec::with_capacity(count), Vec::with_capacity(count));
        for i in 0..count {
            let s = path.at(path.start_s() + i as f32 / rate_hz);
            positions.push(s.position);
            tangents.push(s.tangent);
        }
        Self { start_s: path.start_s(), rate_hz, positions, tangents }
    }

    fn index(&self, t_s: f32) -> (usize, f32) {
        let x = ((t_s - self.start_s) * self.rate_hz).clamp(0.0, (self.positions.len() - 1) as f32);
        let i = (x as usize).min(self.positions.len().saturating_sub(2));
        (i, x - i as f32)
    }

    /// Where the walker should be at `t_s` (clamped to the path's time span).
    #[inline]
    pub fn position(&self, t_s: f32) -> Vec2 {
        if self.positions.len() == 1 {
            return self.positions[0];
        }
        let (i, f) = self.index(t_s);
        self.positions[i].lerp(self.positions[i + 1], f)
    }

    /// Unit direction of travel at `t_s`.
    pub fn tangent(&self, t_s: f32) -> Vec2 {
        if self.tangents.len() == 1 {
            return self.tangents[0];
        }
        let (i, f) = self.index(t_s);
        self.tangents[i].lerp(self.tangents[i + 1], f).normalize_or(self.tangents[i])
    }
}
