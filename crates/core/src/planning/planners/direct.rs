//! Direct transit: the deployment and recovery points as the only waypoints.

use super::{Planner, PlannerError, PlannerView};
use crate::vehicle::mission::GliderSpec;
use crate::vehicle::plan::{Plan, PlanProvenance, Waypoint};

/// Deployment and recovery waypoints only.
#[derive(Debug, Clone, Copy, Default)]
pub struct Direct;

impl Planner for Direct {
    fn id(&self) -> &'static str {
        "direct"
    }

    fn version(&self) -> &'static str {
        "1"
    }

    fn description(&self) -> &'static str {
        "Direct transit: the deployment and recovery points as the only waypoints."
    }

    fn seeded(&self) -> bool {
        false
    }

    fn plan(&self, view: &PlannerView<'_>, glider: &GliderSpec, seed: u64) -> Result<Plan, PlannerError> {
        let defaults = &view.mission.waypoints;
        Ok(Plan {
            glider_id: glider.id.clone(),
            waypoints: vec![
                Waypoint::at(glider.deployment, defaults),
                Waypoint::at(glider.recovery, defaults),
            ],
            provenance: PlanProvenance {
                planner: self.id().to_owned(),
                version: self.version().to_owned(),
                seed,
                params: serde_json::Value::Object(serde_json::Map::new()),
            },
        })
    }
}
