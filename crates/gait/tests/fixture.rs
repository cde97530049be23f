//! The default walk fixture equals `WalkParams::huang1999()` and plans.

use walkspec_gait::{WalkParams, plan};
use walkspec_model::Biped;

#[test]
fn fixture_equals_constructor_and_plans() {
    let text = include_str!("../../../fixtures/walks/huang1999.ron");
    let p = WalkParams::from_ron_str(text).unwrap();
    assert_eq!(p, WalkParams::huang1999());
    let b = Biped::huang1999();
    p.validate(&b).unwrap();
    let pattern = plan(&b, &p).unwrap();
    assert!(pattern.search().candidates > 0);
}
