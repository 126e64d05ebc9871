//! The shape a built-in stage's output must have, as the coordinator checks it
//! when a worker posts it (issue 16): a malformed output is refused (422) and
//! counted as a failed attempt of its job, before anything downstream reads it.
//!
//! The shape is the stage's own output type ([`TrimStageOutput`],
//! [`StabilityStageOutput`], [`PerturbStageOutput`]), the one the next stage decodes, so the check and the
//! consumer can never disagree. An evaluation (the `assemble`, `external` and
//! `combine` stages' output) must decode as one here; the design's evaluation is
//! checked by the coordinator against the study itself (its constraint names), a
//! condition's by the `combine` stage.

use rotor_api::Stage;

use super::{PerturbStageOutput, StabilityStageOutput, TrimStageOutput};

/// Whether `output` is what stage `stage` produces: `Err` says what is wrong.
pub fn check_stage_output(stage: Stage, output: &serde_json::Value) -> Result<(), String> {
    match stage {
        Stage::Trim => decode::<TrimStageOutput>(output).map(|_| ()),
        Stage::Stability => decode::<StabilityStageOutput>(output).map(|_| ()),
        Stage::Perturb { index } => {
            let p: PerturbStageOutput = decode(output)?;
            if p.index != index {
                return Err(format!(
                    "the output is perturbation {}'s, the job is perturbation {index}'s",
                    p.index
                ));
            }
            Ok(())
        }
        // An evaluation: its shape here; the last job's is checked against the
        // study's constraint names by the coordinator, a condition's by `combine`.
        Stage::Assemble | Stage::External | Stage::Combine | Stage::Condition => {
            decode::<rotor_api::Evaluation>(output).map(|_| ())
        }
    }
}

/// `v` decoded as `T`, the error as text.
fn decode<T: serde::de::DeserializeOwned>(v: &serde_json::Value) -> Result<T, String> {
    T::deserialize(v).map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recipe::{DesignContext, perturb_stage, stability_stage, trim_stage};
    use std::collections::BTreeMap;

    #[test]
    fn real_outputs_pass_and_mangled_ones_do_not() {
        let path = concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../studies/case1-soft-inplane.toml"
        );
        let spec =
            rotor_api::StudySpec::from_toml_str(&std::fs::read_to_string(path).unwrap()).unwrap();
        let ctx = DesignContext::new(&spec, &BTreeMap::new()).unwrap();
        let trim = trim_stage(&ctx).unwrap();
        let trim_json = serde_json::to_value(&trim).unwrap();
        assert_eq!(check_stage_output(Stage::Trim, &trim_json), Ok(()));
        let p = perturb_stage(&ctx, &trim, 3).unwrap();
        let p_json = serde_json::to_value(&p).unwrap();
        assert_eq!(
            check_stage_output(Stage::Perturb { index: 3 }, &p_json),
            Ok(())
        );
        let e = check_stage_output(Stage::Perturb { index: 4 }, &p_json).unwrap_err();
        assert!(e.contains("perturbation 3"), "{e}");
        let s = stability_stage(&ctx, &trim).unwrap();
        let s_json = serde_json::to_value(&s).unwrap();
        assert_eq!(check_stage_output(Stage::Stability, &s_json), Ok(()));
        // No stage's output is another's.
        assert!(check_stage_output(Stage::Trim, &p_json).is_err());
        assert!(check_stage_output(Stage::Perturb { index: 3 }, &trim_json).is_err());
        assert!(check_stage_output(Stage::Stability, &trim_json).is_err());
        assert!(check_stage_output(Stage::Stability, &p_json).is_err());
        assert!(check_stage_output(Stage::Trim, &s_json).is_err());
        assert!(check_stage_output(Stage::Perturb { index: 3 }, &s_json).is_err());
        // A field dropped, retyped or nulled (how JSON carries a NaN).
        let mut dropped = trim_json.clone();
        dropped.as_object_mut().unwrap().remove("root_loads");
        let e = check_stage_output(Stage::Trim, &dropped).unwrap_err();
        assert!(e.contains("root_loads"), "{e}");
        let mut dropped = s_json.clone();
        dropped.as_object_mut().unwrap().remove("stability");
        let e = check_stage_output(Stage::Stability, &dropped).unwrap_err();
        assert!(e.contains("stability"), "{e}");
        let mut retyped = s_json.clone();
        retyped["stability"] = serde_json::json!("stable");
        assert!(check_stage_output(Stage::Stability, &retyped).is_err());
        let mut nulled = p_json.clone();
        nulled["residual_norm"] = serde_json::Value::Null;
        assert!(check_stage_output(Stage::Perturb { index: 3 }, &nulled).is_err());
        for junk in [
            serde_json::json!({}),
            serde_json::json!([1, 2]),
            serde_json::json!("x"),
        ] {
            assert!(check_stage_output(Stage::Trim, &junk).is_err(), "{junk}");
            assert!(
                check_stage_output(Stage::Stability, &junk).is_err(),
                "{junk}"
            );
        }
    }
}
