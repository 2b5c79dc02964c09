//! Closed-loop missions: a planner asked at every surfacing. Asking and keeping changes
//! nothing; answers replayed across pauses give the same run as answering in one pass;
//! a refused replacement keeps the glider on its waypoints and is recorded; what a
//! glider is told matches what it flew (its depth-averaged current against the current
//! it sampled, its observations a prefix of the mission's); and the `adaptive-science`
//! baseline re-plans deterministically and gets home.

use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::closed_loop::ClosedLoop;
use glider_core::pipeline::episode::Episode;
use glider_core::pipeline::run::{RunOptions, plan_mission, run_closed_loop, run_plan, run_planner};
use glider_core::planning::planners::{AdaptiveScience, Direct};
use glider_core::planning::replan::{Replanner, Reply, Surfacing};
use glider_core::vehicle::engine::{DivePhase, EventKind, VehicleStatus};
use glider_core::vehicle::plan::Waypoint;

/// Answers from a list, in order; `None` (pause) once it runs out. Records every question.
struct Scripted {
    answers: Vec<Reply>,
    asked: Vec<Surfacing>,
}

impl Replanner for Scripted {
    fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
        self.asked.push(s.clone());
        let k = self.asked.len() - 1;
        self.answers.get(k).cloned()
    }
}

/// Always the same answer.
struct Always(Reply, Vec<Surfacing>);

impl Replanner for Always {
    fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
        self.1.push(s.clone());
        Some(self.0.clone())
    }
}

fn direct(
    ep: &Episode,
) -> (
    glider_core::vehicle::plan::FleetPlan,
    glider_core::vehicle::plan::PlannerRef,
) {
    plan_mission(ep, ep.mission(), &Direct, 1).unwrap()
}

fn closed(ep: &Episode, r: &mut dyn Replanner) -> ClosedLoop {
    let (plan, planner) = direct(ep);
    run_closed_loop(ep, ep.mission().clone(), plan, planner, RunOptions::default(), r).unwrap()
}

fn done(c: ClosedLoop) -> MissionResult {
    match c {
        ClosedLoop::Done(r) => *r,
        ClosedLoop::Waiting(s) => panic!("waiting at t = {}", s.fix.t_s),
    }
}

#[test]
fn asking_and_keeping_is_the_open_loop_run() {
    let ep = glider_tests::csf();
    let (plan, planner) = direct(&ep);
    let open = run_plan(&ep, ep.mission().clone(), plan, planner, RunOptions::default()).unwrap();
    let mut keep = Always(Reply::Keep, Vec::new());
    let kept = done(closed(&ep, &mut keep));
    assert_eq!(kept.fingerprint, open.fingerprint);
    // One question per scheduled surfacing: every arrival at the surface in the track but
    // the last, the recovery.
    let track = &open.runs[0].track;
    let arrivals = track
        .windows(2)
        .filter(|w| w[0].phase != DivePhase::Surface && w[1].phase == DivePhase::Surface)
        .count();
    assert_eq!(open.runs[0].summary.status, VehicleStatus::Recovered);
    assert_eq!(keep.1.len(), arrivals - 1);
    assert!(keep.1.len() > 10);
    let times: Vec<f64> = keep.1.iter().map(|s| s.fix.t_s).collect();
    assert!(times.windows(2).all(|w| w[0] < w[1]), "asked in time order");
    for s in &keep.1 {
        assert_eq!(s.time_left_s, ep.mission().clock.horizon_s - s.fix.t_s);
        assert!(s.fix.fix.t_s == s.fix.t_s && s.fix.dive_fix.t_s < s.fix.t_s);
    }
}

#[test]
fn what_the_glider_is_told_matches_what_it_flew() {
    let ep = glider_tests::csf();
    let mut keep = Always(Reply::Keep, Vec::new());
    let r = done(closed(&ep, &mut keep));
    let run = &r.runs[0];
    let accepted: Vec<_> = r.observations.iter().filter(|o| o.accepted()).collect();
    for s in &keep.1 {
        // The depth-averaged current estimate is the mean current the glider sampled
        // while submerged between its two fixes (dead reckoning is exact here).
        let dive: Vec<_> = run
            .track
            .iter()
            .filter(|x| x.t_s >= s.fix.dive_fix.t_s && x.t_s < s.fix.t_s)
            .collect();
        let mean = |f: fn(&glider_core::vehicle::engine::State) -> Option<f64>| {
            dive.iter().map(|x| f(x).unwrap()).sum::<f64>() / dive.len() as f64
        };
        let (u, v) = (mean(|x| x.current_u_mps), mean(|x| x.current_v_mps));
        let [eu, ev] = s.fix.depth_averaged_current_mps;
        assert!(
            (eu - u).abs() < 2e-3 && (ev - v).abs() < 2e-3,
            "estimate ({eu}, {ev}) vs sampled ({u}, {v})"
        );
        // The fix is where the track is at that time.
        let at = run.track.iter().find(|x| x.t_s == s.fix.t_s).unwrap();
        assert_eq!((at.lon_deg, at.lat_deg), (s.fix.fix.lon_deg, s.fix.fix.lat_deg));
        assert_eq!(at.depth_m, 0.0, "it surfaced");
        // Its observations are the mission's accepted ones up to now, exactly.
        let o = &s.observations;
        let before: Vec<_> = accepted.iter().filter(|x| x.t_s < s.fix.t_s).collect();
        assert_eq!(o.len(), before.len());
        for (i, x) in before.iter().enumerate() {
            assert_eq!(
                (o.t_s[i], o.depth_m[i], o.value[i]),
                (x.t_s, x.depth_m, x.value.unwrap())
            );
        }
    }
    assert!(keep.1.last().unwrap().observations.len() > 100);
}

#[test]
fn answers_replayed_across_pauses_give_the_one_pass_run() {
    let ep = glider_tests::csf();
    let (plan, planner) = plan_mission(&ep, ep.mission(), &AdaptiveScience, 3).unwrap();
    let segments = ep.segmentation(ep.mission()).unwrap();
    let view = ep.planner_view(ep.mission(), &segments);
    // One pass, recording the baseline's answers.
    struct Recording<'a>(Box<dyn Replanner + 'a>, Vec<Reply>);
    impl Replanner for Recording<'_> {
        fn on_surfacing(&mut self, s: &Surfacing) -> Option<Reply> {
            let r = self.0.on_surfacing(s)?;
            self.1.push(r.clone());
            Some(r)
        }
    }
    let mut rec = Recording(
        glider_core::planning::planners::Planner::replanner(&AdaptiveScience, &view, 3).unwrap(),
        Vec::new(),
    );
    let m = ep.mission().clone();
    let one = done(
        run_closed_loop(
            &ep,
            m.clone(),
            plan.clone(),
            planner.clone(),
            RunOptions::default(),
            &mut rec,
        )
        .unwrap(),
    );
    assert!(
        rec.1.iter().any(|r| matches!(r, Reply::Replace(_))),
        "the baseline re-plans"
    );
    // Asynchronously: pause at every question, then replay with one more answer.
    let mut given = Vec::new();
    let replayed = loop {
        let mut s = Scripted {
            answers: given.clone(),
            asked: Vec::new(),
        };
        match run_closed_loop(
            &ep,
            m.clone(),
            plan.clone(),
            planner.clone(),
            RunOptions::default(),
            &mut s,
        )
        .unwrap()
        {
            ClosedLoop::Done(r) => break *r,
            ClosedLoop::Waiting(q) => {
                assert_eq!(s.asked.len(), given.len() + 1);
                assert_eq!(s.asked.last(), Some(&*q));
                given.push(rec.1[given.len()].clone());
            }
        }
    };
    assert_eq!(given.len(), rec.1.len());
    assert_eq!(replayed.fingerprint, one.fingerprint);
}

#[test]
fn a_replacement_across_land_is_refused_and_recorded_and_the_glider_flies_on() {
    let ep = glider_tests::csf();
    let keep = done(closed(&ep, &mut Always(Reply::Keep, Vec::new())));
    // CSF's coast lies north: a waypoint far inland.
    let inland = Waypoint {
        lon_deg: -87.5,
        lat_deg: 30.5,
        acceptance_radius_m: 500.0,
        dwell_s: 0.0,
    };
    let r = done(closed(&ep, &mut Always(Reply::Replace(vec![inland]), Vec::new())));
    assert_eq!(r.runs[0].states, keep.runs[0].states, "the glider kept its waypoints");
    let refused: Vec<&str> = r.runs[0]
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::ReplanFailed { reason, timed_out } => {
                assert!(!timed_out);
                Some(reason.as_str())
            }
            _ => None,
        })
        .collect();
    assert!(!refused.is_empty());
    assert!(
        refused[0].contains("replacement refused") && refused[0].contains("waypoints[0]"),
        "{}",
        refused[0]
    );
    assert_ne!(r.fingerprint, keep.fingerprint, "the refusals are part of the record");
    // A planner that gives up stops being asked after the first failure.
    let mut gone = Always(
        Reply::Failed {
            reason: "the planner process exited".into(),
            timed_out: false,
            retry: false,
        },
        Vec::new(),
    );
    let g = done(closed(&ep, &mut gone));
    assert_eq!(gone.1.len(), 1);
    assert_eq!(g.runs[0].states, keep.runs[0].states);
    // The same failure told in other words (the page's worker saw the exception the CLI's
    // process died of) is the same run: the reason is not fingerprinted, the failure is.
    let mut threw = Always(
        Reply::Failed {
            reason: "ValueError: deliberate".into(),
            timed_out: false,
            retry: false,
        },
        Vec::new(),
    );
    let t = done(closed(&ep, &mut threw));
    assert_eq!(t.fingerprint, g.fingerprint);
    assert_ne!(g.fingerprint, keep.fingerprint, "a failure is in the fingerprint");
}

#[test]
fn replacing_steers_the_glider_and_the_plan_track_follows_the_flown_plan() {
    let ep = glider_tests::csf();
    // At the first surfacing, send the glider to a point west of its track, then home.
    let detour = Waypoint {
        lon_deg: -87.6,
        lat_deg: 29.75,
        acceptance_radius_m: 500.0,
        dwell_s: 0.0,
    };
    let mut s = Scripted {
        answers: vec![Reply::Replace(vec![detour])],
        asked: Vec::new(),
    };
    let mut answers = s.answers.clone();
    answers.extend(core::iter::repeat_n(Reply::Keep, 100));
    s.answers = answers;
    let r = done(closed(&ep, &mut s));
    let ev = &r.runs[0].events;
    assert!(ev.iter().any(
        |e| matches!(&e.kind, EventKind::Replanned { from_index: 1, waypoints, .. } if waypoints == &vec![detour])
    ));
    // Waypoint 1 is now where the glider was told, 2 the detour.
    assert!(
        ev.iter()
            .any(|e| matches!(e.kind, EventKind::WaypointReached { index: 2 })),
        "the detour was reached"
    );
    assert_eq!(r.runs[0].summary.status, VehicleStatus::Recovered);
    // Measured against the leg from where it was told, the glider keeps as near its plan
    // as on the direct route.
    let direct = done(closed(&ep, &mut Always(Reply::Keep, Vec::new())));
    let (t, d) = (&r.metrics.plan_track, &direct.metrics.plan_track);
    assert!(t.max_cross_track_km < 2.0 * d.max_cross_track_km, "{t:?} vs {d:?}");
}

#[test]
fn adaptive_science_is_deterministic_gets_home_and_samples_more_than_direct() {
    for ep in [glider_tests::csf(), glider_tests::dse()] {
        let a = run_planner(&ep, &AdaptiveScience, 1, RunOptions::default()).unwrap();
        let b = run_planner(&ep, &AdaptiveScience, 1, RunOptions::default()).unwrap();
        assert_eq!(a.fingerprint, b.fingerprint);
        let d = run_planner(&ep, &Direct, 1, RunOptions::default()).unwrap();
        let replans = a.runs[0]
            .events
            .iter()
            .filter(|e| matches!(e.kind, EventKind::Replanned { .. }))
            .count();
        assert!(replans >= 2, "{}: {replans} replans", ep.id());
        assert_eq!(a.runs[0].summary.status, VehicleStatus::Recovered, "{}", ep.id());
        assert_eq!(a.metrics.operational.hard_violations, 0);
        let (sa, sd) = (a.metrics.science.skill.unwrap(), d.metrics.science.skill.unwrap());
        eprintln!(
            "{}: adaptive-science S_rec {sa:.4} ({replans} replans), direct {sd:.4}",
            ep.id()
        );
        assert!(sa > sd, "{}: adaptive {sa} vs direct {sd}", ep.id());
    }
}

/// A forecast refreshed daily reaches a closed-loop planner once per issue, at the first
/// surfacing after it, and is the episode's issue itself; the planner view holds the first
/// issue and nothing of the truth; the truth is what the glider flies (a plan that ignores
/// currents flies the same track as without a forecast).
#[test]
fn refreshed_forecasts_reach_the_planner_at_the_next_surfacing() {
    use glider_core::foundation::canonical::to_canonical_file;
    use glider_core::pipeline::run::sealed_view;
    use glider_core::world::currents::ForecastSpec;
    let truth = glider_tests::csf();
    let with = |seed: u64| {
        let mut pack = truth.pack().clone();
        pack.forecast = Some(ForecastSpec {
            error: 1.0,
            seed,
            issue_interval_s: Some(86_400.0),
        });
        Episode::from_pack(pack).unwrap()
    };
    let ep = with(5);
    assert_eq!(ep.forecasts().len(), 3, "issues at 0, 24 and 48 h of a 60 h mission");
    let mut keep = Always(Reply::Keep, Vec::new());
    let kept = done(closed(&ep, &mut keep));
    let delivered: Vec<_> = keep
        .1
        .iter()
        .filter_map(|s| s.forecast.as_ref().map(|f| (s.fix.t_s, f)))
        .collect();
    let last = keep.1.last().unwrap().fix.t_s;
    let due = ep.forecasts()[1..].iter().filter(|f| f.issued_s <= last).count();
    assert!(due >= 1, "the mission outlasts the first day");
    assert_eq!(
        delivered.len(),
        due,
        "each later issue once; the first came with the view"
    );
    for ((t_s, f), issue) in delivered.iter().zip(&ep.forecasts()[1..]) {
        assert_eq!(f.issued_s, issue.issued_s);
        // The issue's currents as planners receive them: its generators' parameters withheld.
        assert_eq!(f.currents, issue.currents.spec().for_planners());
        let first_after = keep.1.iter().find(|s| s.fix.t_s >= issue.issued_s).unwrap();
        assert_eq!(
            *t_s, first_after.fix.t_s,
            "delivered at the first surfacing after its issue"
        );
    }
    // The glider flies the truth.
    let plain = done(closed(&truth, &mut Always(Reply::Keep, Vec::new())));
    assert_eq!(kept.runs[0].track, plain.runs[0].track);
    // The view holds the first issue, and changes with the forecast's seed, never with the truth.
    let view = |e: &Episode| {
        let m = e.mission().clone();
        to_canonical_file(&sealed_view(e, &m).unwrap()).unwrap()
    };
    let m = ep.mission().clone();
    assert_eq!(
        sealed_view(&ep, &m).unwrap().currents,
        ep.forecasts()[0].currents.spec().for_planners()
    );
    assert_ne!(view(&ep), view(&with(6)));
    assert_ne!(view(&ep), view(&truth));
}
