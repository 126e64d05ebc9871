//! What the jobs of one design (and of one study) share, and where a stage gets it:
//! the design's set-up ([`DesignContext`]: tuned blade, modal model) and the
//! baseline design's peak-to-peak root loads M_yRB, M_xRB (Eqs. 6-7).
//!
//! Both are deterministic functions of the study (with a sweep design's parameters
//! applied) and the design's variables, so a source that keeps them between jobs
//! (the worker's cache) gives the same bits as [`Fresh`], which builds them anew.

use std::collections::BTreeMap;
use std::sync::Arc;

use rotor_api::StudySpec;

use super::trim_stage::{BaselineLoads, baseline_loads};
use super::{DesignContext, RecipeError};

/// Where [`run_stage_with`](super::run_stage_with) gets a design's set-up and the
/// study's baseline root loads. Implementations must return exactly what
/// [`DesignContext::new`] and [`baseline_loads`] return for the same arguments.
pub trait SharedInputs {
    /// The set-up of `variables` in `study` (study-file parameters already applied).
    fn context(
        &self,
        study: &StudySpec,
        variables: &BTreeMap<String, f64>,
    ) -> Result<Arc<DesignContext>, RecipeError>;

    /// The peak-to-peak root loads of `study`'s baseline design and its trim.
    fn baseline_loads(&self, study: &StudySpec) -> Result<Arc<BaselineLoads>, RecipeError>;
}

/// Builds everything anew for every job: nothing is kept.
#[derive(Debug, Clone, Copy, Default)]
pub struct Fresh;

impl SharedInputs for Fresh {
    fn context(
        &self,
        study: &StudySpec,
        variables: &BTreeMap<String, f64>,
    ) -> Result<Arc<DesignContext>, RecipeError> {
        DesignContext::new(study, variables).map(Arc::new)
    }

    fn baseline_loads(&self, study: &StudySpec) -> Result<Arc<BaselineLoads>, RecipeError> {
        baseline_loads(study).map(Arc::new)
    }
}
