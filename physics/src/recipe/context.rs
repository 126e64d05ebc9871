//! What every stage of one design needs: the study, the design's values and its
//! rotor model.

use std::collections::BTreeMap;

use rotor_api::StudySpec;

use super::RecipeError;
use crate::setup::{DesignValues, RotorSetup, design_values, rotor_setup};

/// The study, the design's variable values (validated, missing ones at their
/// baseline) and its rotor set-up. Deterministic in its inputs, so building it once
/// per job or once per design gives the same numbers.
#[derive(Debug, Clone)]
pub struct DesignContext {
    pub spec: StudySpec,
    pub values: DesignValues,
    pub setup: RotorSetup,
}

impl DesignContext {
    /// Validates `variables` against the study and builds the rotor model.
    pub fn new(spec: &StudySpec, variables: &BTreeMap<String, f64>) -> Result<Self, RecipeError> {
        let values = design_values(spec, variables)?;
        let setup = rotor_setup(spec, &values)?;
        Ok(Self {
            spec: spec.clone(),
            values,
            setup,
        })
    }

    /// Whether this design is the study's baseline design (every variable at its
    /// baseline value, exactly).
    pub fn is_baseline(&self) -> bool {
        self.values == self.spec.baseline_design()
    }
}
