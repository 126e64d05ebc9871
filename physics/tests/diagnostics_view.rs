//! The built-in analysis's diagnostics read through `rotor_api::diagnostics`, the
//! typed view that `rotor plot` (and any page of the coordinator) uses: on every
//! study file every section parses, nothing is left unparsed, and each value
//! equals what the physics wrote. A field renamed on either side fails here.

mod common;

use std::collections::BTreeMap;

use rotor_api::diagnostics::{Diagnostics as View, ModeKind};
use rotor_physics::recipe::{self, Diagnostics};

#[test]
fn every_study_files_diagnostics_parse_into_the_typed_view() {
    for name in [
        "case1-soft-inplane.toml",
        "case2-stiff-inplane.toml",
        "case3-starting-set.toml",
        "bo105.toml",
    ] {
        let spec = common::study(name);
        let e = recipe::evaluate(&spec, &BTreeMap::new()).unwrap();
        let d = Diagnostics::of(&e).unwrap();
        let v = View::read(&e.diagnostics);
        assert!(v.unparsed.is_empty(), "{name}: {:?}", v.unparsed);

        let values = v.values.as_ref().expect("values");
        assert_eq!(values.len(), spec.design_variables.len(), "{name}");
        assert_eq!(v.advance_ratio, Some(d.advance_ratio));
        assert_eq!(v.t_f_s, Some(d.t_f_s));
        assert_eq!(v.t_f_minus_limit_s, Some(d.t_f_minus_limit_s));
        assert_eq!(v.needs_restoration, Some(d.needs_restoration));

        let t = v.trim.as_ref().expect("trim");
        assert_eq!(t.theta_1s_deg, d.trim.theta_1s_deg);
        assert_eq!(t.iterations, d.trim.iterations);

        let modes = v.modes.as_ref().expect("modes");
        assert_eq!(modes.len(), d.modes.len());
        for (a, b) in modes.iter().zip(&d.modes) {
            assert_eq!(
                (a.kind, a.ordinal, a.frequency_per_rev),
                (b.kind, b.ordinal, b.frequency_per_rev)
            );
        }

        let s = v.stability.as_ref().expect("stability");
        assert_eq!(s.exponents.len(), d.stability.exponents.len());
        for (a, b) in s.exponents.iter().zip(&d.stability.exponents) {
            assert_eq!((a.kind, a.ordinal), (b.kind, b.ordinal));
            assert_eq!(a.real_per_rev, b.real_per_rev);
            assert_eq!(a.damping_ratio, b.damping_ratio);
        }
        assert!(v.exponent(ModeKind::Lag, 1).is_some(), "{name}");

        let f = v.flight.as_ref().expect("flight");
        assert_eq!(f.derivatives.m_q, d.flight.derivatives.m_q);
        assert_eq!(f.derivatives.z_theta_1s, d.flight.derivatives.z_theta_1s);
        assert_eq!(f.derivatives_paper.m_w, d.flight.derivatives_paper.m_w);
        assert_eq!(f.eigenvalues.len(), 4);
        assert_eq!(f.eigenvalues[0].re, d.flight.eigenvalues[0].re);
        assert_eq!(
            f.modes.phugoid.roots[0].re,
            d.flight.modes.phugoid.roots[0].re
        );
        assert_eq!(
            f.modes.short_period.oscillatory,
            d.flight.modes.short_period.oscillatory
        );
        assert_eq!(f.phugoid_real_part_per_s, e.objective);
        assert_eq!(f.settings.t_f_limit_s, spec.constraints.t_f_limit_s);

        let r = v.root_loads.as_ref().expect("root loads");
        assert_eq!(r.flap_bending_ratio, d.root_loads.flap_bending_ratio);
        assert_eq!(r.torsion_ratio, d.root_loads.torsion_ratio);
        assert_eq!(r.design.torsion, d.root_loads.design.torsion);
        assert_eq!(
            r.baseline.peak_to_peak.flap_bending,
            d.root_loads.baseline.peak_to_peak.flap_bending
        );
    }
}
