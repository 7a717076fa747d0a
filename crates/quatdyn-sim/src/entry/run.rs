//! The run: the 6-DOF equations integrated from the case's initial state to its first stop event (impact,
//! the time limit or the Mach floor), with the fuze window's first sight of the ground.

use quatdyn_dyn::attitude::RigidBody;
use quatdyn_dyn::error::DynError;
use quatdyn_dyn::ode::{solve, Event, Options};
use quatdyn_dyn::sixdof::{LoadModel, Loads, RigidState, SixDofOde};

use quatdyn_rot::vector::norm;

use super::{EntryCase, Start, MAX_STEPS};
use crate::error::{bad, SimError};

impl EntryCase {
    /// Integrates the entry to a stop condition.
    pub fn run(&self) -> Result<Trajectory, SimError> {
        self.run_with_progress(&mut |_, _| true)
    }

    /// As [`run`](Self::run), calling `progress(t, altitude)` about every 0.5 % of the descent; returning false
    /// cancels the run (an error).
    pub fn run_with_progress(&self, progress: &mut dyn FnMut(f64, f64) -> bool) -> Result<Trajectory, SimError> {
        let y0 = self.initial_state()?;
        let i = &self.integrator;
        let body = RigidBody::new(self.vehicle.mass.inertia_cg_b())?;
        let loads = EntryLoads { case: self };
        let mut ode = SixDofOde::new(self.vehicle.mass.mass(), body, loads, i.stabilization)?;
        let t_eval = self.output_dt.map(|dt| {
            let n = (self.stop.time / dt).floor() as usize;
            (0..=n).map(|k| k as f64 * dt).filter(|t| *t <= self.stop.time).collect()
        });
        let opts = Options {
            method: i.method,
            rtol: i.rtol,
            atol: i.atol,
            dt: i.dt,
            max_step: i.max_step,
            max_steps: MAX_STEPS,
            t_eval,
            // with an output interval the steps are kept besides the samples; without one the samples are the steps
            record_steps: self.output_dt.is_some(),
            ..Options::default()
        };
        let stop_alt = self.stop.altitude;
        let h0 = self.start.position().0;
        let span = (h0 - stop_alt).max(1.0);
        let mut next_report = 0.0;
        let mut calls = 0usize;
        let mut cancelled = false;
        let mut events = vec![Event::new(
            |t, y| {
                let h = self.altitude(t, y)?;
                let done = (h0 - h) / span;
                calls += 1;
                // every 0.5 % of the descent, and every 2000 steps so a slow descent still reports (and can be
                // interrupted)
                if done >= next_report || calls.is_multiple_of(2000) {
                    next_report = next_report.max(done + 0.005);
                    if !progress(t, h) {
                        cancelled = true;
                        return Err(DynError::Model("cancelled".into()));
                    }
                }
                Ok(h - stop_alt)
            },
            -1,
            true,
        )];
        if let Some(m) = self.stop.mach {
            events.push(Event::new(
                move |t, y| {
                    let a = self.air_relative(t, &RigidState::from_array(y))?;
                    Ok(norm(&a.v_air_i) / a.air.speed_of_sound - m)
                },
                -1,
                true,
            ));
        }
        let fuze_range = self.fuze_range();
        let fuze_event = events.len();
        if let Some(range) = fuze_range {
            // the slant range falling through the fuze range, located on the dense output (the window spins
            // with the body, so the range swings once a revolution: no sampling interval would do); a boresight
            // that misses the ground counts as far
            events.push(Event::new(
                move |t, y| {
                    let hit = self.fuze_hit(t, y).map_err(|e| DynError::Model(e.to_string()))?;
                    Ok(hit.map_or(1e15, |h| h.range) - range)
                },
                -1,
                false,
            ));
        }
        // a start at (or below) the stop altitude that is not climbing has nothing to fly: the event below looks
        // for the altitude falling through the stop altitude and would never see it fall from there
        if let Start::Initial(s) = &self.start {
            if s.altitude <= stop_alt && s.velocity_ned[2] >= 0.0 {
                drop(events);
                // the steps are kept beside the samples only with an output interval (as `record_steps`)
                let (step_t, step_y) =
                    if self.output_dt.is_some() { (vec![0.0], vec![y0]) } else { (Vec::new(), Vec::new()) };
                return Ok(Trajectory {
                    t: vec![0.0],
                    y: vec![y0],
                    fuze: None,
                    step_t,
                    step_y,
                    stopped_by: StopReason::Altitude,
                    n_steps: 0,
                    n_rejected: 0,
                    n_rhs: 0,
                });
            }
        }
        let sol = solve(&mut ode, (0.0, self.stop.time), y0, &opts, &mut events);
        drop(events);
        let sol = match sol {
            Err(_) if cancelled => return Err(bad("run cancelled")),
            r => r?,
        };
        let mut t = sol.t;
        let mut y = sol.y;
        let stopped_by = match sol.terminated_by {
            Some(0) => StopReason::Altitude,
            Some(_) => StopReason::Mach,
            None => StopReason::Time,
        };
        if let Some(hit) = sol.events.iter().find(|e| Some(e.index) == sol.terminated_by) {
            if t.last().is_none_or(|&tl| tl < hit.t) {
                t.push(hit.t);
                y.push(hit.y);
            }
        }
        let fuze = match sol.events.iter().find(|e| fuze_range.is_some() && e.index == fuze_event) {
            Some(e) => Some((e.t, self.altitude(e.t, &e.y)?)),
            None => None,
        };
        Ok(Trajectory {
            t,
            y,
            fuze,
            step_t: sol.step_t,
            step_y: sol.step_y,
            stopped_by,
            n_steps: sol.n_steps,
            n_rejected: sol.n_rejected,
            n_rhs: sol.n_rhs,
        })
    }
}

struct EntryLoads<'a> {
    case: &'a EntryCase,
}

impl LoadModel for EntryLoads<'_> {
    #[inline]
    fn loads(&mut self, t: f64, s: &RigidState, mass: f64) -> Result<Loads, DynError> {
        let f = self.case.flight(t, s)?;
        let force_i = f.q_ib.rotate_vector(f.aero.force_b) + f.gravity_i * mass;
        Ok(Loads { force_i, torque_b: f.aero.moment_b })
    }
}

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StopReason {
    Altitude,
    Mach,
    Time,
}

impl StopReason {
    #[must_use]
    pub fn as_str(&self) -> &'static str {
        match self {
            StopReason::Altitude => "altitude",
            StopReason::Mach => "mach",
            StopReason::Time => "time",
        }
    }
}

/// The integrated states and work counters of a run.
#[derive(Clone, Debug)]
pub struct Trajectory {
    /// Output samples (the scenario's output interval, or every step), ending at the stop point.
    pub t: Vec<f64>,
    pub y: Vec<[f64; 13]>,
    /// (time, altitude) where the fuze boresight's slant range first fell to the window's `fuze_range`.
    pub fuze: Option<(f64, f64)>,
    /// Every integrator step, ending at the stop point; empty when the output is every step (`t`, `y` are then
    /// the steps).
    pub step_t: Vec<f64>,
    pub step_y: Vec<[f64; 13]>,
    pub stopped_by: StopReason,
    pub n_steps: usize,
    pub n_rejected: usize,
    pub n_rhs: usize,
}
