//! Subcycling: the ball's own passes (solid elements and gas) run once per
//! window of several steps of the strings and contacts.
//!
//! On a racket the step is set by the strings and the ball–string contact
//! (½ of the penalty's step, see `step`), 1.1 µs on the reference bed, while the
//! ball's elements are stable up to 3–4 µs outside the most crushed part of the
//! contact. Running the solid pass at every string step spent two thirds of it.
//!
//! The scheme is impulse multiple time stepping (r-RESPA: Tuckerman, Berne &
//! Martyna, J. Chem. Phys. 97, 1992; the nodal-partition subcycling of
//! Belytschko, Yen & Mullen 1979 treats the interface the same way for a
//! force that acts on every node of the group): the ball's forces fₖ, evaluated
//! at the start tₖ of window k, are applied as the kick
//! Δv = fₖ/m · (Tₖ₋₁ + Tₖ)/2, as central difference does with a step of the
//! window's length T, and the positions drift through the window under the fast
//! forces alone at the short step. A window of one step is the plain central
//! difference. Kick–drift–kick splitting is symplectic for any window that the
//! slow forces alone would be stable at, so a window is at most
//! `dt_scale` × the ball's stable step at its start, as a step was.
//!
//! The short step stays what the fast passes allow; the window is a whole number
//! m of them, m = ⌊T_ball / Δt⌋. The count falls at once when the ball's
//! step falls, but rises only after the ball has allowed one more step for
//! `RISE_WINDOWS` windows in a row, and by one: a window length that flips
//! between m and m + 1 steps from one window to the next would pump the ball's
//! short modes as an alternating step does (see `step`).
//!
//! When the fast step has to shrink inside a window the window ends early, and
//! the kick it opened with, planned for its full length, is corrected by
//! fₖ₋₁(T_actual − T_planned)/2 at the next one.
//!
//! Off by default (`RunOptions::ball_subcycling`): on the free racket it saves a
//! quarter of the ball's passes (3000 of 3931 steps, 28 m/s 23 deg), since the felt
//! crushed under the strings allows only 1–2.4 µs through most of the contact, and
//! it agrees within 1 % at most points, but beside the throat of the flexible
//! design variant it gave 9.73 m/s against 8.54 at every step (8.29 at a shorter
//! step). Why there is not known yet.

/// Windows in a row the ball must allow m + 1 steps before the count rises.
pub const RISE_WINDOWS: usize = 8;

/// The window being run and the one before it.
#[derive(Debug, Clone, Copy, Default)]
pub struct Window {
    /// Time the window started [s].
    pub start: f64,
    /// Planned length [s] and short step [s] of the current window.
    pub planned: f64,
    pub step: f64,
    /// Short steps per window [-].
    pub count: usize,
    /// Windows in a row the ball has allowed more steps [-].
    rise_streak: usize,
    /// Actual and planned length of the window before [s] (0 before the first).
    pub previous_actual: f64,
    pub previous_planned: f64,
}

/// Kick durations [s] at the start of a window: `(new, old)`, for the forces
/// just evaluated and for those of the window before.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kick {
    pub new: f64,
    pub old: f64,
}

impl Window {
    /// Plan the window starting at `time` [s] from the ball's allowed window
    /// `ball_step` [s] (`dt_scale` × its stable step) and the fast passes' step
    /// `fast_step` [s] (already limited in its rise). Returns the kick of the
    /// window's start.
    pub fn open(&mut self, time: f64, ball_step: f64, fast_step: f64) -> Kick {
        let fast_step = fast_step.min(ball_step);
        // the ratio carries a few ulps of slack so a ball step exactly m fast steps long gives m
        let allowed = ((ball_step / fast_step) * (1.0 + 1e-12)).floor().max(1.0) as usize;
        let count = if self.count == 0 || allowed < self.count {
            self.rise_streak = 0;
            allowed
        } else if allowed > self.count {
            self.rise_streak += 1;
            if self.rise_streak >= RISE_WINDOWS {
                self.rise_streak = 0;
                self.count + 1
            } else {
                self.count
            }
        } else {
            self.rise_streak = 0;
            self.count
        };
        self.start = time;
        self.count = count;
        self.step = fast_step;
        self.planned = count as f64 * fast_step;
        Kick { new: 0.5 * (self.previous_actual + self.planned), old: 0.5 * (self.previous_actual - self.previous_planned) }
    }

    /// Short step [s] inside the window, for the fast passes' stable step
    /// `fast_stable` [s] now: the planned one unless the fast passes need less.
    pub fn inner_step(&self, fast_stable: f64) -> f64 {
        self.step.min(fast_stable)
    }

    /// Whether the window ends at `time` [s], the next step being about `next` [s]
    /// long: it would otherwise run past its planned length.
    pub fn ends(&self, time: f64, next: f64) -> bool {
        time - self.start + next > self.planned * (1.0 + 1e-9)
    }

    /// Close the window at `time` [s]; returns its length [s].
    pub fn close(&mut self, time: f64) -> f64 {
        self.previous_actual = time - self.start;
        self.previous_planned = self.planned;
        self.previous_actual
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A toy of the ball on the strings: mass 0 (a ball node) on a "ball" spring
    /// ω_b to the wall, run in windows; a soft "contact" spring ω_c from it to mass 1,
    /// which hangs on a stiff "string" spring ω_s to the wall, both run every short
    /// step. Returns the largest energy over the first `n / 10` windows and over
    /// all `n`, each relative to the first.
    fn toy_energy(omega_ball: f64, omega_contact: f64, omega_string: f64, ball_step: f64, fast_step: f64, n: usize) -> (f64, f64) {
        let (mut x, mut v) = ([1.0, -0.3], [0.0, 0.2]);
        let slow = |x: &[f64; 2]| [-omega_ball * omega_ball * x[0], 0.0];
        let fast = |x: &[f64; 2]| {
            let c = -omega_contact * omega_contact * (x[0] - x[1]);
            [c, -c - omega_string * omega_string * x[1]]
        };
        let energy = |x: &[f64; 2], v: &[f64; 2]| {
            0.5 * (v[0] * v[0] + v[1] * v[1])
                + 0.5 * (omega_ball * x[0]).powi(2)
                + 0.5 * (omega_contact * (x[0] - x[1])).powi(2)
                + 0.5 * (omega_string * x[1]).powi(2)
        };
        let e0 = energy(&x, &v);
        let mut w = Window::default();
        let (mut time, mut dt_prev, mut early, mut peak) = (0.0, 0.0, 1.0f64, 1.0f64);
        let (mut f_slow, mut f_slow_old) = (slow(&x), [0.0; 2]);
        let mut f_fast = fast(&x);
        for k in 0..n {
            let kick = w.open(time, ball_step, fast_step);
            let mut first = true;
            loop {
                let dt = w.inner_step(fast_step);
                let h = if dt_prev > 0.0 { 0.5 * (dt_prev + dt) } else { 0.5 * dt };
                for i in 0..2 {
                    v[i] += f_fast[i] * h;
                    if first {
                        v[i] += f_slow[i] * kick.new + f_slow_old[i] * kick.old;
                    }
                    x[i] += v[i] * dt;
                }
                first = false;
                time += dt;
                dt_prev = dt;
                f_fast = fast(&x);
                if w.ends(time, dt) {
                    break;
                }
            }
            w.close(time);
            f_slow_old = f_slow;
            f_slow = slow(&x);
            peak = peak.max(energy(&x, &v) / e0);
            if k < n / 10 {
                early = peak;
            }
        }
        (early, peak)
    }

    /// Windows of 1 to 7 string steps, up to 0.9 of the ball spring's own limit
    /// 2/ω_b, with the contact a third as stiff as the ball and strings 3 to 12
    /// times stiffer, at 0.9 of their limit: the energy stays bounded (the same
    /// peak over 20 000 windows as over the first 2 000; the peak itself is the
    /// O((ωΔt)²) difference of central difference's half-step velocities; the
    /// worst case, strings only 3 times stiffer, beats up to × 1.890 and stays
    /// there over 10⁶ windows).
    #[test]
    fn ball_windows_on_fast_strings_stay_bounded() {
        let mut counts = std::collections::BTreeSet::new();
        for k in 0..19 {
            let omega_string = 3.0 + 0.5 * k as f64;
            let fast_step = 0.9 * 2.0 / (omega_string * omega_string + 0.1).sqrt();
            for ratio in [0.3, 0.45, 0.6, 0.75, 0.9] {
                let ball_step = ratio * 2.0 / (1.0f64 + 0.1).sqrt();
                let (early, peak) = toy_energy(1.0, 0.3, omega_string, ball_step, fast_step, 20_000);
                counts.insert(((ball_step / fast_step) * (1.0 + 1e-12)).floor() as usize);
                assert!(
                    peak < 1.05 * early && peak < 2.0,
                    "strings ω {omega_string}, window {ratio} of the limit: energy × {early:.3} then × {peak:.3}"
                );
            }
        }
        assert!(counts.contains(&1) && counts.iter().any(|&m| m >= 5), "windows tried: {counts:?}");
    }

    /// Past the ball's own limit the windows blow up, as central difference would.
    #[test]
    fn ball_windows_past_the_limit_blow_up() {
        let (_, peak) = toy_energy(1.0, 0.3, 6.0, 2.2, 0.25, 2000);
        assert!(peak > 100.0, "energy × {peak:.3}");
    }

    #[test]
    fn windows_of_one_step_are_central_difference() {
        let mut w = Window::default();
        let k = w.open(0.0, 1.0, 2.0);
        assert_eq!((w.count, w.planned), (1, 1.0));
        assert_eq!(k, Kick { new: 0.5, old: 0.0 });
        assert!(w.ends(1.0, 1.0));
        assert_eq!(w.close(1.0), 1.0);
        let k = w.open(1.0, 1.0, 2.0);
        assert_eq!(k, Kick { new: 1.0, old: 0.0 });
    }

    #[test]
    fn the_count_falls_at_once_and_rises_only_after_a_run_of_windows() {
        let mut w = Window::default();
        w.open(0.0, 3.5, 1.0);
        assert_eq!(w.count, 3);
        w.open(3.0, 2.2, 1.0);
        assert_eq!(w.count, 2);
        for k in 0..RISE_WINDOWS - 1 {
            w.open(5.0 + k as f64, 4.0, 1.0);
            assert_eq!(w.count, 2, "window {k}");
        }
        w.open(20.0, 4.0, 1.0);
        assert_eq!(w.count, 3, "one more step after the run, not two");
        // a ball step alternating between allowing 3 and 4 never raises the count
        for k in 0..100 {
            w.open(30.0 + k as f64, if k % 2 == 0 { 4.2 } else { 3.1 }, 1.0);
            assert_eq!(w.count, 3);
        }
    }

    /// A fast step that shrinks inside a window ends it early, and the next kick
    /// corrects the one planned for the full window.
    #[test]
    fn a_window_cut_short_keeps_the_impulse() {
        let mut w = Window::default();
        w.open(0.0, 3.0, 1.0);
        assert!(!w.ends(1.0, 0.4));
        assert!(!w.ends(2.4, 0.4));
        assert!(w.ends(2.8, 0.4));
        assert!((w.close(2.8) - 2.8).abs() < 1e-15);
        let k = w.open(2.8, 3.0, 1.0);
        assert!((k.new - 0.5 * (2.8 + 3.0)).abs() < 1e-15);
        assert!((k.old - 0.5 * (2.8 - 3.0)).abs() < 1e-15);
    }
}
