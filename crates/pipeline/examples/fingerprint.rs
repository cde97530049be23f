//! Prints a fingerprint (FNV-1a of the `Debug` text, which shows every `f64` to its last bit)
//! of each part of the pipeline's results for a set of walks, to show that a change to the
//! pipeline's arithmetic leaves every result bit-identical:
//! `cargo run --release -p walkspec-pipeline --example fingerprint > before.txt`, change,
//! run again, `diff before.txt after.txt`.
//!
//! Walks: the default, 6 steps, the paper timing, the terrain fixtures of `fixtures/walks/`
//! (stairs up and down, the 10-degree ramp), the default without compensation and the
//! default on the spring-damper ground law (eq. 6).

use walkspec_dynamics::{NormalLawConfig, SpringDamper};
use walkspec_pipeline::{Inputs, Results, run};

fn fnv(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

fn walks() -> Vec<(String, Inputs)> {
    let mut out = vec![("default".to_string(), Inputs::huang1999())];
    let mut six = Inputs::huang1999();
    six.walk.steps = 6;
    out.push(("6 steps".to_string(), six));
    let mut paper = Inputs::huang1999();
    paper.walk = paper.walk.paper_timing();
    out.push(("paper timing".to_string(), paper));
    for name in ["stairs_up", "stairs_down", "ramp_10deg"] {
        let path = format!(
            "{}/../../fixtures/walks/{name}.ron",
            env!("CARGO_MANIFEST_DIR")
        );
        let walk = std::fs::read_to_string(&path)
            .map_err(|e| e.to_string())
            .and_then(|t| walkspec_gait::WalkParams::from_ron_str(&t).map_err(|e| e.to_string()))
            .unwrap_or_else(|e| panic!("{path}: {e}"));
        out.push((
            name.to_string(),
            Inputs {
                walk,
                ..Inputs::huang1999()
            },
        ));
    }
    let mut plain = Inputs::huang1999();
    plain.reference.compensate = false;
    out.push(("no compensation".to_string(), plain));
    let mut spring = Inputs::huang1999();
    spring.ground.normal = NormalLawConfig::SpringDamper(SpringDamper {
        stiffness: 2.0e5,
        damping: 2.0e3,
    });
    out.push(("spring-damper ground".to_string(), spring));
    out
}

fn parts(r: &Results) -> Vec<(&'static str, String)> {
    let reference = &r.reference;
    let duration = reference.pattern().duration();
    let exact: Vec<_> = (0..=2000)
        .map(|k| reference.eval_exact(k as f64 * duration / 2000.0))
        .collect();
    vec![
        ("pattern", format!("{:?}", r.pattern)),
        ("trajectory", format!("{:?}", r.trajectory)),
        (
            "reference",
            format!(
                "{:?} {:?} {:?} {}",
                reference.schedule(),
                reference.table(),
                exact,
                reference.deepest_penetration()
            ),
        ),
        ("initial_q", format!("{:?}", r.initial_q)),
        ("simulation", format!("{:?}", r.simulation)),
        ("specs", format!("{:?}", r.specs)),
        ("base_deviation", format!("{:?}", r.base_deviation)),
        ("estimate", format!("{:?}", r.estimate)),
        ("tracking", format!("{:?}", r.tracking)),
    ]
}

fn main() {
    for (name, inputs) in walks() {
        match run(&inputs) {
            Ok(r) => {
                for (part, text) in parts(&r) {
                    println!("{name:>22} {part:>15} {:016x}", fnv(&text));
                }
                println!(
                    "{name:>22} {:>15} {:?}",
                    "walked",
                    walkspec_pipeline::walked_values(&r.base_deviation, &r.tracking)
                );
            }
            Err(e) => println!("{name:>22} error: {e}"),
        }
    }
}
