//! Running a batch's cases: outside planners one case at a time (one process each), the
//! built-in planners' missions spread over threads, each distinct open-loop flight flown
//! once (`glider_core::pipeline::flights`: a deterministic planner makes the same plan
//! at every seed, and the flight depends on the plan, not on who made it). Every result
//! lands in its case's place, so the files are the same at any thread count and with or
//! without the sharing.

use anyhow::{Context, Result, bail};
use glider_core::pipeline::artifact::MissionResult;
use glider_core::pipeline::benchmark::{self, Case};
use glider_core::pipeline::flights::{Planned, plan_group};
use glider_core::pipeline::run::RunOptions;
use glider_core::planning::planners::{self, Planner};
use glider_core::vehicle::flight::vehicle::FlightTier;
use glider_core::vehicle::mission::DivePreset;

use crate::batch::Loaded;
use crate::outside::OutsidePlanners;

/// The cases that ran with their results (matrix order), a line for each case whose
/// outside planner failed (the batch goes on without it), and how many flights the
/// built-in planners' cases took.
pub struct Ran<'a> {
    /// Cases with a result, in the matrix's order.
    pub cases: Vec<Case<'a>>,
    /// Their results.
    pub results: Vec<MissionResult>,
    /// Outside planners' failures, one line each.
    pub failures: Vec<String>,
    /// Distinct flights flown for the built-in planners' cases.
    pub flights: usize,
}

/// Threads for `--threads N`: N, or every core for 0.
pub fn threads(requested: usize) -> usize {
    if requested > 0 {
        requested
    } else {
        std::thread::available_parallelism().map_or(1, usize::from)
    }
}

/// How a case is named in progress and errors.
pub fn label(case: &Case<'_>, tier: FlightTier) -> String {
    format!(
        "{} {} seed {} {} {}",
        case.episode,
        case.planner,
        case.seed,
        case.dive.name(),
        tier.name()
    )
}

/// Runs every case at a tier, with a progress bar.
pub fn run_cases<'a>(
    loaded: &[Loaded],
    cases: &[Case<'a>],
    tier: FlightTier,
    outside: &mut OutsidePlanners,
    threads: usize,
    checkpoints: Option<&crate::resume::Checkpoints>,
) -> Result<Ran<'a>> {
    let bar = indicatif::ProgressBar::new(cases.len() as u64);
    bar.set_style(
        indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} missions {msg}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    let options = |case: &Case<'_>| RunOptions {
        dive: Some(case.dive),
        flight: Some(tier),
        ..RunOptions::default()
    };
    let mut slots: Vec<Option<MissionResult>> = (0..cases.len()).map(|_| None).collect();
    let mut failures = Vec::new();
    let asked: Vec<usize> = (0..cases.len()).filter(|&k| outside.has(cases[k].planner)).collect();
    for k in asked {
        let case = &cases[k];
        let name = label(case, tier);
        bar.set_message(name.clone());
        if let Some(r) = checkpoints.and_then(|c| c.load(&name)) {
            slots[k] = Some(r);
            bar.inc(1);
            continue;
        }
        let l = episode_of(loaded, case)?;
        match outside.run_case(&l.episode, &l.planners_case(case), options(case)) {
            Ok(r) => {
                if let Some(c) = checkpoints {
                    c.store(&name, &l.episode, &r)?;
                }
                slots[k] = Some(r);
            }
            Err(e) => failures.push(format!("{name}: {e:#}")),
        }
        bar.inc(1);
    }
    let built_in: Vec<usize> = (0..cases.len()).filter(|&k| !outside.has(cases[k].planner)).collect();
    let workers = threads.clamp(1, built_in.len().max(1));
    bar.set_message(format!("built-in planners on {workers} threads"));
    // Plan every case (one view per episode and dive policy), then fly each distinct
    // flight once (a closed-loop case always).
    let mut groups: Vec<((usize, DivePreset), Vec<usize>)> = Vec::new();
    for &k in &built_in {
        let at = (loaded_index(loaded, &cases[k])?, cases[k].dive);
        match groups.iter_mut().find(|(g, _)| *g == at) {
            Some((_, ks)) => ks.push(k),
            None => groups.push((at, vec![k])),
        }
    }
    // A group that cannot be planned together (its preflight fails, a planner is
    // unknown) has each case flown alone, which meets the error at the case's own place
    // in the matrix and under its own label.
    let by_group = in_parallel(
        &groups,
        workers,
        |((l, _), ks)| -> Vec<(usize, Result<Option<Planned>>)> {
            let l = &loaded[*l];
            let asked: Vec<Case<'_>> = ks.iter().map(|&k| l.planners_case(&cases[k])).collect();
            let planned = asked
                .iter()
                .map(|c| planners::by_id(c.planner))
                .collect::<Result<Vec<_>, _>>()
                .ok()
                .and_then(|planners| {
                    let pairs: Vec<(&dyn Planner, u64)> =
                        planners.iter().zip(&asked).map(|(p, c)| (p.as_ref(), c.seed)).collect();
                    plan_group(&l.episode, options(&cases[ks[0]]), &pairs).ok()
                });
            match planned {
                Some(planned) => ks
                    .iter()
                    .zip(planned)
                    .map(|(&k, p)| (k, p.with_context(|| label(&cases[k], tier))))
                    .collect(),
                None => ks.iter().map(|&k| (k, Ok(None))).collect(),
            }
        },
    )?;
    let mut planned: Vec<(usize, Result<Option<Planned>>)> = by_group.into_iter().flatten().collect();
    planned.sort_by_key(|(k, _)| *k);
    let planned: Vec<Result<Option<Planned>>> = planned.into_iter().map(|(_, p)| p).collect();
    let mut first_of_key = std::collections::BTreeSet::new();
    let mut to_fly = Vec::new();
    for (&k, p) in built_in.iter().zip(&planned) {
        match p {
            Ok(Some(p)) if !first_of_key.insert(p.key()) => {}
            _ => to_fly.push(k),
        }
    }
    let flown = in_parallel(&to_fly, workers, |&k| -> Result<MissionResult> {
        let case = &cases[k];
        let slot = built_in
            .binary_search(&k)
            .map_err(|_| anyhow::anyhow!("case {k} is not a built-in planner's"))?;
        let l = episode_of(loaded, case)?;
        let r = match &planned[slot] {
            Ok(Some(p)) => p.fly(&l.episode),
            _ => benchmark::run_case_at(&l.episode, &l.planners_case(case), tier),
        };
        bar.inc(1);
        r.with_context(|| label(case, tier))
    })?;
    // Matrix order: the first failing case is reported whatever thread met it first. A
    // shared case is credited from the slot of the first case with its key, so each
    // flight is held once.
    let mut flown_at: std::collections::BTreeMap<String, usize> = std::collections::BTreeMap::new();
    let mut flown = to_fly.iter().copied().zip(flown).peekable();
    for (&k, p) in built_in.iter().zip(planned) {
        let result = match flown.next_if(|(f, _)| *f == k) {
            Some((_, r)) => {
                if let Ok(Some(p)) = &p {
                    flown_at.insert(p.key().to_owned(), k);
                }
                r?
            }
            None => {
                let p = p?.context("a case flown alone was not flown")?;
                let first = flown_at.get(p.key()).context("a shared flight was not flown")?;
                let from = slots[*first].as_ref().context("a shared flight has no result")?;
                bar.inc(1);
                p.credit(from).with_context(|| label(&cases[k], tier))?
            }
        };
        slots[k] = Some(result);
    }
    bar.finish_and_clear();
    let (ran, results) = cases.iter().zip(slots).filter_map(|(c, r)| Some((*c, r?))).unzip();
    Ok(Ran {
        cases: ran,
        results,
        failures,
        flights: to_fly.len(),
    })
}

fn episode_of<'l>(loaded: &'l [Loaded], case: &Case<'_>) -> Result<&'l Loaded> {
    Ok(&loaded[loaded_index(loaded, case)?])
}

fn loaded_index(loaded: &[Loaded], case: &Case<'_>) -> Result<usize> {
    loaded
        .iter()
        .position(|l| l.id == case.episode && l.seed.is_none_or(|s| s == case.seed))
        .context("episode loaded")
}

/// `f` over `items` on up to `threads` threads, the results in `items`' order.
fn in_parallel<T: Sync, R: Send>(items: &[T], threads: usize, f: impl Fn(&T) -> R + Sync) -> Result<Vec<R>> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let done = std::sync::Mutex::new(Vec::with_capacity(items.len()));
    std::thread::scope(|s| {
        for _ in 0..threads.clamp(1, items.len().max(1)) {
            s.spawn(|| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(item) = items.get(k) else { break };
                    let r = f(item);
                    if let Ok(mut d) = done.lock() {
                        d.push((k, r));
                    }
                }
            });
        }
    });
    let mut done = done
        .into_inner()
        .map_err(|_| anyhow::anyhow!("a benchmark thread panicked"))?;
    if done.len() != items.len() {
        bail!(
            "a benchmark thread stopped early ({} of {} missions)",
            done.len(),
            items.len()
        );
    }
    done.sort_by_key(|(k, _)| *k);
    Ok(done.into_iter().map(|(_, r)| r).collect())
}
