//! Playback of the fitted walk: where in it the viewer is, whether it plays, how fast, and what happens at its end.

/// Where playback is in the walk and how it moves on.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Playback {
    time_s: f32,
    playing: bool,
    /// 1 = real time.
    speed: f32,
    /// At the end: start again, else stop there.
    looping: bool,
}

impl Default for Playback {
    /// Paused at the start, at real time, looping.
    fn default() -> Self {
        Self { time_s: 0.0, playing: false, speed: 1.0, looping: true }
    }
}

impl Playback {
    /// Where playback is in the walk, s.
    pub fn time_s(&self) -> f32 {
        self.time_s
    }

    /// Moves playback to `time_s`; [`Self::keep_within`] holds it inside the walk. A time that is no number is
    /// refused, since every frame is looked up from it.
    pub fn seek(&mut self, time_s: f32) {
        if time_s.is_finite() {
            self.time_s = time_s;
        }
    }

    /// Moves playback by `by_s` (a frame on or back), never before the start.
    pub fn step(&mut self, by_s: f32) {
        self.seek((self.time_s + by_s).max(0.0));
    }

    /// Holds playback inside a walk of `duration_s` (none yet: at 0).
    pub fn keep_within(&mut self, duration_s: f32) {
        self.time_s = self.time_s.clamp(0.0, duration_s.max(0.0));
    }

    pub fn is_playing(&self) -> bool {
        self.playing
    }

    pub fn set_playing(&mut self, playing: bool) {
        self.playing = playing;
    }

    /// Plays if paused, pauses if playing (the play button, Space).
    pub fn toggle(&mut self) {
        self.playing = !self.playing;
    }

    /// The playback rate, 1 being real time.
    pub fn speed(&self) -> f32 {
        self.speed
    }

    /// Sets the playback rate; a rate that is no number, or plays backwards, is refused.
    pub fn set_speed(&mut self, speed: f32) {
        if speed.is_finite() && speed >= 0.0 {
            self.speed = speed;
        }
    }

    /// True when playback starts again at the end, false when it stops there.
    pub fn looping(&self) -> bool {
        self.looping
    }

    pub fn set_looping(&mut self, looping: bool) {
        self.looping = looping;
    }

    /// Moves playback on by `dt_s` of wall time, at its speed, over a walk of `duration_s`: past the end it starts
    /// again, looping, or stops at the end. A walk with no length has nowhere to go.
    pub fn advance(&mut self, dt_s: f32, duration_s: f32) {
        if !self.playing || duration_s <= 0.0 {
            return;
        }
        self.time_s += dt_s * self.speed;
        if self.time_s > duration_s {
            if self.looping {
                self.time_s = self.time_s.rem_euclid(duration_s);
            } else {
                self.time_s = duration_s;
                self.playing = false;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn playing() -> Playback {
        let mut p = Playback::default();
        p.set_playing(true);
        p
    }

    #[test]
    fn it_starts_paused_at_the_start_in_real_time_and_looping() {
        let p = Playback::default();
        assert_eq!((p.time_s(), p.is_playing(), p.speed(), p.looping()), (0.0, false, 1.0, true));
    }

    #[test]
    fn paused_it_stays_where_it_is() {
        let mut p = Playback::default();
        p.seek(0.5);
        p.advance(1.0, 2.0);
        assert_eq!(p.time_s(), 0.5);
    }

    #[test]
    fn it_advances_at_its_speed() {
        let mut p = playing();
        p.set_speed(2.0);
        p.advance(0.25, 2.0);
        assert_eq!(p.time_s(), 0.5);
        p.set_speed(0.5);
        p.advance(1.0, 2.0);
        assert_eq!(p.time_s(), 1.0);
    }

    #[test]
    fn looping_it_starts_again_past_the_end() {
        let mut p = playing();
        p.advance(1.5, 2.0);
        p.advance(1.0, 2.0);
        assert!((p.time_s() - 0.5).abs() < 1e-5, "{}", p.time_s());
        assert!(p.is_playing());
        // Even a step longer than the walk lands inside it.
        p.advance(5.25, 2.0);
        assert!((p.time_s() - 1.75).abs() < 1e-5, "{}", p.time_s());
    }

    #[test]
    fn not_looping_it_stops_at_the_end() {
        let mut p = playing();
        p.set_looping(false);
        p.advance(5.0, 2.0);
        assert_eq!((p.time_s(), p.is_playing()), (2.0, false));
        // Played again from the end, it stops there at once.
        p.toggle();
        p.advance(0.1, 2.0);
        assert_eq!((p.time_s(), p.is_playing()), (2.0, false));
    }

    #[test]
    fn a_walk_with_no_length_does_not_move_it() {
        let mut p = playing();
        p.seek(0.3);
        p.advance(1.0, 0.0);
        p.advance(1.0, -1.0);
        assert_eq!((p.time_s(), p.is_playing()), (0.3, true));
        p.keep_within(0.0);
        assert_eq!(p.time_s(), 0.0);
    }

    #[test]
    fn seeking_and_stepping_stay_in_the_walk() {
        let mut p = Playback::default();
        p.seek(3.0);
        p.keep_within(2.0);
        assert_eq!(p.time_s(), 2.0);
        p.step(-0.5);
        assert_eq!(p.time_s(), 1.5);
        p.step(-4.0);
        assert_eq!(p.time_s(), 0.0, "never before the start");
        p.seek(f32::NAN);
        p.set_speed(f32::INFINITY);
        p.set_speed(-1.0);
        assert_eq!((p.time_s(), p.speed()), (0.0, 1.0), "no number is taken");
    }
}
