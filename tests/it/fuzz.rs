//! Property tests over what users type: `--set`, `--param`, `--change`, `--shard` strings and any
//! value of any numeric config key. Never a panic: either a clear error or a valid robot that
//! simulates (a few steps here; the CLI turns each error into one `error:` line).

use proptest::prelude::*;

use quadgait::controller::GaitParams;
use quadgait::model::{ConfigOverride, Robot, RobotConfig};
use quadgait::run::experiment::ParamChange;
use quadgait::run::sweep::{Shard, SweepAxis};
use quadgait::sim::Simulation;

/// Every numeric key of the shipped config, dotted (`servo.stiffness_nm_per_rad`, `body.com_mm.1`).
fn numeric_keys() -> Vec<String> {
    fn walk(prefix: &str, v: &toml::Value, out: &mut Vec<String>) {
        match v {
            toml::Value::Table(t) => {
                for (k, v) in t {
                    let key = if prefix.is_empty() {
                        k.clone()
                    } else {
                        format!("{prefix}.{k}")
                    };
                    walk(&key, v, out);
                }
            }
            toml::Value::Array(a) => {
                for (i, v) in a.iter().enumerate() {
                    walk(&format!("{prefix}.{i}"), v, out);
                }
            }
            toml::Value::Float(_) | toml::Value::Integer(_) => out.push(prefix.to_owned()),
            _ => {}
        }
    }
    let table = RobotConfig::resolved_table(&RobotConfig::default_path(), &[]).expect("config");
    let mut out = Vec::new();
    walk("", &toml::Value::Table(table), &mut out);
    out
}

/// Values a user might type, absurd ones included.
fn any_value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(f64::NEG_INFINITY),
        Just(0.0),
        Just(-1.0),
        Just(1e308),
        Just(1e-300),
        -1e6..1e6f64,
        -10.0..10.0f64,
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn flag_strings_parse_or_say_why(s in ".{0,40}") {
        let _ = ConfigOverride::parse(&s);
        let _ = SweepAxis::parse(&s);
        let _ = ParamChange::parse(&s);
        let _ = quadgait::sim::Push::parse(&s);
        let _ = Shard::parse(&s);
        let _ = Shard::from_slurm(&s, Some(&s), &s);
    }

    #[test]
    fn any_parsed_push_round_trips_and_applies_a_finite_bounded_force(
        at in -1.0e3f64..1.0e6, f in proptest::array::uniform3(-2.0e3f64..2.0e3),
        d in -1.0f64..100.0,
    ) {
        let text = format!("{at}:{},{},{}:{d}", f[0], f[1], f[2]);
        if let Ok(p) = quadgait::sim::Push::parse(&text) {
            prop_assert!(p.force_n.is_finite() && p.force_n.length() <= quadgait::sim::MAX_PUSH_N);
            prop_assert!(p.duration_s > 0.0 && p.duration_s <= quadgait::sim::MAX_PUSH_S);
            let event = quadgait::run::script::RunEvent::Push(p);
            prop_assert_eq!(quadgait::run::script::RunEvent::parse("push", &event.to_arg()), Ok(event));
        }
    }

    #[test]
    fn structured_flag_strings_parse_or_say_why(
        key in "[a-z_.]{1,30}",
        a in any_value(),
        b in any_value(),
        c in any_value(),
    ) {
        if let Err(e) = SweepAxis::parse(&format!("{key}={a}:{b}:{c}")) {
            prop_assert!(!e.to_string().is_empty());
        }
        if let Err(e) = ParamChange::parse(&format!("{a}:{key}={b}")) {
            prop_assert!(!e.to_string().is_empty());
        }
    }

    #[test]
    fn any_value_of_any_config_key_is_refused_or_simulates(
        index in 0usize..1000,
        value in any_value(),
    ) {
        let keys = numeric_keys();
        let key = &keys[index % keys.len()];
        let o = ConfigOverride::number(key, value);
        match Robot::load_with(&RobotConfig::default_path(), &[o]) {
            Err(e) => prop_assert!(!e.to_string().is_empty()),
            Ok(robot) => {
                if let Ok(mut sim) = Simulation::new(&robot, GaitParams::PAPER_WALK) {
                    for _ in 0..20 {
                        if sim.step().is_err() {
                            break;
                        }
                    }
                }
            }
        }
    }
}
