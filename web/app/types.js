// The shapes the page works with, as JSDoc typedefs for `tsc --checkJs`; nothing here runs.
// Three groups: the experiment spec (the core's `ExperimentSpec` JSON, `glider_core::design`,
// as far as the page reads or writes it), what the science worker answers (mirroring today's
// JSON exactly: `WebExperiment::summary`, `segments`, `preflight`, `plan` and the slices in
// crates/web/src/studio.rs, `WebResult::metrics` in crates/web/src/lib.rs, and `describe`,
// `runOne` and `hello` in web/science-worker.js), and the page's own session, autosaved to
// IndexedDB. When the Rust side changes a shape, change it here.

// ---- The experiment spec ----

/** @typedef {{lon_deg: number, lat_deg: number}} GeoPoint */
/** @typedef {{west_deg: number, south_deg: number, east_deg: number, north_deg: number}} BoundingBox */
/** @typedef {{start: number, step: number, len: number}} Axis */
/** @typedef {{lon: Axis, lat: Axis}} Geometry  A regular lon/lat grid (`geometry_json` in studio.rs). */
/** @typedef {{name: string, polygon: GeoPoint[]}} Region  A no-go zone or a target region. */

/**
 * @typedef {object} RegionSpec
 * @property {BoundingBox} domain
 * @property {number} resolution_deg
 * @property {"bilinear" | "bicubic"} reconstruction
 * @property {number} shallow_threshold_m
 * @property {Region[]} no_go
 * @property {unknown} [relief]  a dropped relief, as `importRelief` gave it
 */

/**
 * @typedef {{source: "frozen"} | {source: "off"} | {source: "analytic", field: Record<string, unknown>}
 *   | {source: "imported", field: unknown}} CurrentsChoice
 */

/**
 * @typedef {{std: number, min_wavelength_m: number, max_wavelength_m: number, modes: number, seed: number}} Roughness
 * @typedef {{source: "frozen"} | {source: "off"} | {source: "osse", spec: OsseSpec, roughness: Roughness | null}
 *   | {source: "imported", reference: unknown, prior: unknown, uncertainty?: unknown, sampling_value?: unknown}} ScienceChoice
 */

/**
 * @typedef {{mode: "off"}
 *   | {mode: "sectors", center: GeoPoint, count: number, assign: number[]}
 *   | {mode: "corridor", line: GeoPoint[], half_width_m: number}
 *   | {mode: "targets", regions: Region[]}
 *   | {mode: "reachable"}
 *   | {mode: "partition", method: "voronoi" | "strips"}} SegmentSpec
 */

/**
 * @typedef {object} DivePolicy  `DivePolicy` (a preset's or a custom one)
 * @property {string} name
 * @property {number} target_depth_m
 * @property {number} min_altitude_m
 * @property {number} surface_interval_s
 * @property {number} [dive_rate_mps]
 * @property {number} [climb_rate_mps]
 * @property {number} [surface_duration_s]
 */

/**
 * @typedef {object} FlightVehicle  `FlightVehicle` (`slocum_vehicle` in studio.rs)
 * @property {"kinematic" | "steady-flight" | "dynamic-flight"} tier
 * @property {number} pitch_deg
 * @property {number} pump_cc
 * @property {Record<string, number>} [coefficients]
 * @property {number} [density_kgm3]
 * @property {number} [k1]
 * @property {number} [k2]
 */

/**
 * @typedef {object} Vehicle
 * @property {number} speed_mps
 * @property {number} max_turn_rate_deg_s
 * @property {number} max_vertical_speed_mps
 * @property {FlightVehicle} [flight]  absent for the kinematic tier
 */

/**
 * @typedef {object} GliderSpec
 * @property {string} id
 * @property {GeoPoint} deployment
 * @property {GeoPoint} recovery
 * @property {number} recovery_radius_m
 * @property {Vehicle} vehicle
 * @property {DivePolicy} dive
 */

/**
 * @typedef {object} MissionSpec
 * @property {{start_utc: string, horizon_s: number, output_dt_s: number, integration_dt_s: number}} clock
 * @property {GliderSpec[]} fleet
 * @property {{acceptance_radius_m: number, dwell_s: number}} waypoints  defaults for new waypoints
 * @property {{interval_s: number, min_depth_m: number, noise_std: number, noise_seed?: number, variable?: string}} observation
 */

/** @typedef {{lon_deg: number, lat_deg: number, acceptance_radius_m: number, dwell_s: number}} Waypoint */
/** @typedef {{planner: string, version: string, seed: number, params: unknown}} PlanProvenance */
/** @typedef {{glider_id: string, waypoints: Waypoint[], provenance: PlanProvenance}} Plan */
/** @typedef {{plans: Plan[]}} FleetPlan */
/** @typedef {{source: "planner", planner: string, seed: number} | {source: "plan", plan: FleetPlan, answers?: RecordedAnswer[]}} RouteChoice */
/**
 * A closed-loop planner's answer at a surfacing, as a spec records it (`pipeline::closed_loop::RecordedAnswer`).
 * @typedef {{glider_id: string, t_s: number, answer: "replace" | "failed", waypoints?: Waypoint[], reason?: string, timed_out?: boolean}} RecordedAnswer
 */

/**
 * @typedef {{error: number, seed: number, issue_interval_s?: number}} ForecastSpec  `world::currents::ForecastSpec`
 */

/**
 * @typedef {{horizontal_scale_m: number, vertical_scale_m: number, time_scale_s: number | null, prior_weight: number}} Kernel
 */

/**
 * @typedef {object} Spec  `ExperimentSpec`: what `glider-range run --spec` reads
 * @property {string} format
 * @property {string} base
 * @property {RegionSpec} region
 * @property {CurrentsChoice} currents
 * @property {ForecastSpec} [forecast]  planners see a forecast of the currents, not the currents
 * @property {ScienceChoice} science
 * @property {Kernel} [kernel]  the evaluator's kernel instead of the science stage's
 * @property {number} [prior_error]  the prior's error level against the reference (1: as given)
 * @property {boolean} [prior_bias_only]  the prior is the reference plus its prior's mean error
 * @property {SegmentSpec} segments
 * @property {MissionSpec} mission
 * @property {RouteChoice} route
 * @property {boolean} [check_plan]  true when absent
 */

// ---- What the science worker answers ----

/** @typedef {{v: number, id: number, kind: "progress", stage: string, done: number, total: number}} Progress */

/** @typedef {{id: string, version: string, description: string}} PlannerInfo */
/** An OSSE generator's name with its parameters beside it (`OsseSpec` in glider_core). @typedef {{generator: string} & Record<string, unknown>} OsseSpec */
/** @typedef {{name: string, description: string, schema: import("./paramform.js").Schema}} GeneratorInfo */

/**
 * @typedef {object} Hello
 * @property {number} protocol
 * @property {PlannerInfo[]} planners  the core's registry, in its order
 * @property {GeneratorInfo[]} scienceGenerators  the core's OSSE generators, in list order
 * @property {string[]} currentGenerators  the analytic current generators' preset names
 * @property {Record<string, DivePolicy>} divePresets  fixed, shallow, deep
 * @property {FlightVehicle} slocumVehicle
 * @property {Kernel} saturatedKernel  the evaluator of the reference paper's saturated regime
 * @property {string[]} families  the seeded ocean families of the robust benchmark
 * @property {{geometry: Geometry, depths: Float32Array}} relief  the ETOPO5 source relief
 */

/**
 * A provenance record (`Provenance` in glider_core, serialised): a file, an operation on
 * others, or a generator; the masks, segments and mission say "user-defined".
 * @typedef {{kind: "source", source: string, variable: string, sha256: string, window?: BoundingBox, conversions?: string[]}
 *   | {kind: "derived", operation: string, from: Provenance[]}
 *   | {kind: "generator", name: string, params: unknown}
 *   | string} Provenance
 */

/** @typedef {{stage: string, object: string, sha256: string, provenance: Provenance}} SummaryPart */

/**
 * @typedef {{mode: "off"} | {mode: "analytic", field: unknown}
 *   | {mode: "gridded", times_s: number[], depths_m: number[], geometry: Geometry,
 *      policy: {time: string, depth: string, horizontal: string}}} CurrentsSummary
 */

/**
 * @typedef {object} ScienceSummary
 * @property {string} variable
 * @property {string} units
 * @property {number[]} times_s
 * @property {number[]} depths_m
 * @property {Geometry} geometry
 * @property {number} lattice_points
 * @property {Kernel} kernel
 * @property {{valid_min: number, valid_max: number}} qc
 */

/**
 * @typedef {object} BuildSummary  `WebExperiment::summary`
 * @property {string} title
 * @property {string} digest  the episode digest
 * @property {BoundingBox} domain
 * @property {Geometry} grid
 * @property {{ocean: number, shallow: number, land: number, no_go: number, no_data: number}} cells
 * @property {CurrentsSummary} currents
 * @property {{issued_s: number, skill: number | null}[]} forecasts  what planners see, in issue order; empty: the truth
 * @property {ScienceSummary} science
 * @property {SummaryPart[]} parts  one per persisted object, in stage order
 */

/** @typedef {{glider_id: string, separation_km: number, lower_bound_h: number, slack_h: number}} Preflight */

/**
 * @typedef {object} Segments  `WebExperiment::segments`
 * @property {Geometry} geometry
 * @property {string[]} names
 * @property {number[]} cell  index of the first segment holding each node, −1 for none
 * @property {{name: string, at: GeoPoint}[]} targets
 */

/**
 * @typedef {object} Built  `describe` in science-worker.js: the answer to `build`
 * @property {BuildSummary} summary
 * @property {Geometry} grid  the mission grid
 * @property {Float32Array} depths  m, positive down, row-major
 * @property {Uint8Array} classes  0 ocean, 1 shallow, 2 land, 3 no-go, 4 no data
 * @property {Preflight[]} [preflight]
 * @property {string} [preflightError]  why preflight refused the mission
 * @property {Segments} [segments]
 * @property {string} [segmentsError]
 */

/** @typedef {{id: string, version: string, seed: number}} PlannerRef */
/**
 * The route's own preflight (`RouteBudget` in glider_core::vehicle::plan): length from the
 * deployment through every waypoint, its still-water time at the vehicle's speed with the
 * dwells, and the horizon's slack over that.
 * @typedef {{glider_id: string, route_km: number, still_water_h: number, slack_h: number}} RouteBudget
 */
/**
 * @typedef {{sha256: string, plan: FleetPlan, planner: PlannerRef, budget: RouteBudget[], crossing?: string | null}} PlanReply
 * `WebExperiment::plan`; `crossing` is the plan check's refusal, there only when the check is off and the plan crosses
 */

/**
 * @typedef {object} Metrics  `Metrics` (operational, dive and science flattened)
 * @property {number} executed_distance_km
 * @property {number} through_water_distance_km
 * @property {number} duration_h
 * @property {boolean} completed
 * @property {boolean} recovered
 * @property {number | null} recovery_time_h
 * @property {number} hard_violations
 * @property {number} clearance_violations
 * @property {number} waypoints_reached
 * @property {number | null} min_altitude_m
 * @property {number} shallow_time_h
 * @property {number} states
 * @property {number} dives
 * @property {number | null} max_sampled_depth_m
 * @property {number | null} mean_observation_depth_m
 * @property {number} accepted_observations
 * @property {number} total_observations
 * @property {number} [pump_work_j]  flight tiers only
 * @property {number} planned_distance_km  deployment → waypoints → recovery
 * @property {number} max_cross_track_km  farthest from the leg being flown
 * @property {number} mean_cross_track_km
 * @property {number | null} mean_along_track_current_mps  positive: the current helped
 * @property {number | null} mean_cross_track_current_mps  positive: pushed to the right
 * @property {number} still_water_duration_h  the same plan with no current
 * @property {number | null} still_water_recovery_time_h
 * @property {number | null} current_time_gain_h  still-water recovery time − this one
 * @property {number | null} skill
 * @property {number} rmse_prior
 * @property {number} rmse_post
 * @property {number} lattice_points
 * @property {number} observations_used
 * @property {number} obs_to_lattice_ratio
 */

/**
 * @typedef {object} RunValue  `runOne` in science-worker.js: the answer to `run`
 * @property {string} fingerprint
 * @property {Metrics} metrics
 * @property {string} digest  the episode digest
 * @property {Record<string, string>} files  artifact name → text (track.csv, observations.csv, …)
 * @property {Uint8Array} bundle  the zip `glider-range run --bundle` writes
 * @property {number} elapsedMs
 */

/** @typedef {RunValue} BatchValue  one run of `batch`, whole (the gallery archives it) */

/** @typedef {{planner: string, seed: number, values?: (number | null)[], fingerprint?: string, error?: string}} OceanRow  one mission of `robustOcean` */
/** @typedef {{estimate: number, lo: number, hi: number}} Interval */
/**
 * @typedef {{planner: string, n: number, mean: Interval | null, p_first: number | null,
 *   vs_baseline: {n: number, difference: Interval, win_rate: number} | null}} PlannerRow
 * @typedef {{metric: string, higher_is_better: boolean, rows: PlannerRow[], complete_seeds: number, kendall_tau_mean: number | null}} MetricTable
 * @typedef {{baseline: string, resamples: number, level: number, families: {family: string, seeds: number[], planners: string[], metrics: MetricTable[]}[]}} Stats  `stats.json`, the comparison of planners
 */

/** @typedef {{lon: number[], lat: number[], u: (number | null)[], v: (number | null)[]}} CurrentSlice */
/** @typedef {{n: number, domain: BoundingBox, values: (number | null)[]}} FieldSlice  a science role or the reference */

/** @typedef {{geometry: Geometry, convention: string, relief: unknown}} ImportedRelief */
/** @typedef {{field: unknown, lines: string[]}} ImportedCurrents */
/** @typedef {{field: {field: unknown, provenance: unknown}, lines: string[]}} ImportedScience  one role's field, as `science.<role>` takes it */
/** @typedef {{episode: string, title: string, fingerprint: string, metrics: Metrics}} VerifiedBundle */

/**
 * The value each request resolves with (`WorkerClient.request`), the science worker's
 * and (`inspect` … `importPlan`) the files worker's.
 * @typedef {object} Replies
 * @property {Hello} hello
 * @property {string} defaultSpec  the spec as JSON text
 * @property {string} sciencePreset  generator parameters as JSON text
 * @property {string} currentPreset  generator parameters as JSON text
 * @property {Built} build
 * @property {CurrentSlice} currentSlice
 * @property {FieldSlice} scienceSlice
 * @property {{values: (number | null)[]}} scienceCurtain
 * @property {PlanReply} plan
 * @property {RunValue} run
 * @property {FieldSlice} revealReference
 * @property {BatchValue[]} batch
 * @property {OceanRow[]} robustOcean
 * @property {Stats} compareRows
 * @property {null} load  the wasm module handed to a new worker (protocol.js)
 * @property {null} prepare  the spec's episode built ahead of its `build`
 * @property {{grid: unknown, units: string}} importContext  what the files worker needs of a spec to import for it
 * @property {{report: any, elapsedMs: number}} inspect  `glider-range inspect --json`'s report (files.js's Report)
 * @property {{report: any, csv: string, elapsedMs: number}} fieldAudit  audit.json and audit.csv
 * @property {{kind: string, dtype: string, nodata?: number, levels: {width: number, height: number}[]}} openCog
 * @property {{window: any, elapsedMs: number}} cogWindow  a COG's window, read by range requests
 * @property {ImportedRelief} importRelief
 * @property {ImportedRelief & {bytes_fetched: number, requests: number, file_bytes: number}} importReliefUrl  a COG's mission window, read by range requests
 * @property {ImportedCurrents} importCurrents
 * @property {ImportedScience} importScience
 * @property {FleetPlan} importPlan
 * @property {FleetPlan} outsidePlan  an outside planner's answer, checked (glider-range-planner/1)
 * @property {{waiting?: any, answers?: RecordedAnswer[]}} closedLoop  the next surfacing question, or the recorded answers
 * @property {VerifiedBundle} verifyBundle
 * @property {Uint8Array} compareBundles  the comparison zip (`glider-range compare`)
 * @property {string} sealedView  planner-view.json (`glider-range planner-view --spec`)
 */

/**
 * What the store needs of a worker's client (protocol.js's `WorkerClient`, or a
 * fake in the unit tests).
 * @typedef {object} Client
 * @property {<K extends keyof Replies>(op: K, args?: object, onProgress?: (p: Progress) => void) => Promise<Replies[K]>} request
 * @property {() => void} cancel
 */

// ---- The session ----

/**
 * @typedef {object} RunRecord  one run of the session (the runs table, the scatter, "change one thing")
 * @property {string} label
 * @property {string} planner
 * @property {string} fingerprint
 * @property {string} digest
 * @property {Metrics} metrics
 * @property {Spec | null} spec  null for a re-imported bundle
 */

/**
 * @typedef {object} KeptRoute  a route kept for comparison in the Routes tab
 * @property {string} name
 * @property {RouteChoice} route
 * @property {string} source  the planner (or imported plan's planner)
 * @property {number} waypoints
 * @property {string} sha  the plan's sha256
 * @property {number | null} skill
 * @property {number | null} distance  executed distance (km)
 */

/** @typedef {{a: RunRecord, b: RunRecord, factor: string, value: string}} Comparison */

/**
 * @typedef {object} Session  what is autosaved to IndexedDB and restored on reload
 * @property {number} version
 * @property {Spec} spec
 * @property {KeptRoute[]} kept
 * @property {RunRecord[]} runs
 * @property {Comparison | null} compare
 * @property {RunRecord} [last]  the last run of the current experiment
 * @property {string} [tab]  the tab open when it was saved (display state, never in an artifact)
 * @property {RobustKept} [robust]  the last comparison over many oceans, shown again after a reload
 */

/**
 * A comparison over many oceans as Validate ran it: its choices, its rows and the core's statistics.
 * @typedef {{family: string, n: number, planners: string[], baseline: string, forecastError: number,
 *   workers: number, ms: number, rows: OceanRow[], stats: Stats}} RobustKept
 */

/** @typedef {Record<string, string>} TrackRow  a row of track.csv or observations.csv, by column */

/**
 * The last slice a tab asked for, shown on the map and in the 3D view.
 * @typedef {{kind: "currents", value: CurrentSlice, t_s: number, depth_m: number}
 *   | {kind: "science" | "reference", value: FieldSlice, role: string, label: string, t_s: number, depth_m: number}} Slice
 */

/**
 * @typedef {"spec" | "refused" | "tab" | "run" | "session" | "restored" | "slice" | "progress"} Change
 * What a notification says changed: `spec` a committed edit (spec, built, plan), `tab` the
 * selected tab, `run` a fresh run's artifacts, `session` the runs, kept routes or
 * comparison, `restored` the session once restored at start, `slice` the last slice shown,
 * `progress` the current request's progress.
 */

export {};
