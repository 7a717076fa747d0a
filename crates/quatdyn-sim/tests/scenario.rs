//! The typed scenario against its text: the numbers `params` lists are those of the resolved TOML read as
//! plain TOML (the oracle: every float and every quantity string of the written file, the walk Monte Carlo
//! used before the scenario was typed), the resolved file reads back to the same numbers bit for bit, and a
//! setter sets its number and no other.

use std::path::PathBuf;

use quatdyn_sim::scenario::Scenario;
use quatdyn_sim::units::parse_any;

fn examples() -> Vec<(String, String)> {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../examples");
    let mut out = vec![
        ("default".to_string(), String::new()),
        ("window".to_string(), "[vehicle]\npreset = \"window\"\n".to_string()),
        (
            "table aero".to_string(),
            "[vehicle]\npreset = \"empty\"\n[aerodynamics]\nmodel = \"coefficients\"\nC_D = { mach = [0.5, 2.0], \
             values = [0.4, 1.0] }\nC_m_alpha = -0.1\n[stop]\nmach = 0.5\n"
                .to_string(),
        ),
    ];
    for dir in [root.clone(), root.join("nesc")] {
        let mut files: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.path()).collect();
        files.sort();
        for p in files.into_iter().filter(|p| p.extension().is_some_and(|e| e == "toml")) {
            out.push((p.display().to_string(), std::fs::read_to_string(&p).unwrap()));
        }
    }
    out
}

/// Every float and quantity of a TOML table by dotted key, arrays of named tables by name.
fn text_numbers(prefix: &str, t: &toml::Table, out: &mut Vec<(String, &'static str, f64)>) {
    for (k, v) in t {
        let key = if prefix.is_empty() { k.clone() } else { format!("{prefix}.{k}") };
        match v {
            toml::Value::Float(x) => out.push((key, "", *x)),
            toml::Value::String(s) => {
                if let Some((x, dim)) = parse_any(s) {
                    out.push((key, dim.si(), x));
                }
            }
            toml::Value::Table(sub) => text_numbers(&key, sub, out),
            toml::Value::Array(items) => {
                for sub in items.iter().filter_map(|i| i.as_table()) {
                    if let Some(name) = sub.get("name").and_then(|n| n.as_str()) {
                        text_numbers(&format!("{key}.{name}"), sub, out);
                    }
                }
            }
            _ => {}
        }
    }
}

fn bits(p: &[quatdyn_sim::scenario::params::Parameter]) -> Vec<(String, &'static str, u64)> {
    p.iter().map(|p| (p.key.clone(), p.unit, p.value.to_bits())).collect()
}

#[test]
fn parameters_are_the_numbers_of_the_resolved_text() {
    for (name, text) in examples() {
        let resolved = Scenario::from_toml(&text).unwrap().resolved(None).unwrap();
        let written = resolved.write().unwrap();
        let mut want = Vec::new();
        text_numbers("", &written.parse::<toml::Table>().unwrap(), &mut want);
        want.sort_by(|a, b| a.0.cmp(&b.0));
        let want: Vec<_> = want.into_iter().map(|(k, u, v)| (k, u, v.to_bits())).collect();
        assert_eq!(bits(&resolved.parameters()), want, "{name}");
    }
}

#[test]
fn the_resolved_text_reads_back_to_the_same_numbers() {
    for (name, text) in examples() {
        let resolved = Scenario::from_toml(&text).unwrap().resolved(None).unwrap();
        let again = Scenario::from_toml(&resolved.write().unwrap()).unwrap();
        assert_eq!(bits(&again.parameters()), bits(&resolved.parameters()), "{name}");
        assert_eq!(again.resolved(None).unwrap().write().unwrap(), resolved.write().unwrap(), "{name}");
    }
}

#[test]
fn a_setter_sets_its_number_and_no_other() {
    for (name, text) in examples() {
        let resolved = Scenario::from_toml(&text).unwrap().resolved(None).unwrap();
        let p = resolved.parameters();
        let keys: Vec<String> = p.iter().map(|p| p.key.clone()).collect();
        let setters = resolved.setters(&keys).unwrap();
        for (i, s) in setters.iter().enumerate() {
            let mut c = resolved.clone();
            c.apply(&[*s], &[1234.5]);
            let q = c.parameters();
            for (j, (a, b)) in p.iter().zip(&q).enumerate() {
                let want = if i == j { 1234.5 } else { a.value };
                assert_eq!(
                    (b.key.as_str(), b.value.to_bits()),
                    (a.key.as_str(), want.to_bits()),
                    "{name}: {}",
                    keys[i]
                );
            }
        }
    }
}
