//! Every shipped scenario loads; the example validates and equals the defaults.

use std::path::Path;

#[test]
fn shipped_scenarios_load() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "toml") {
            waylay_scenario::load(&p).unwrap_or_else(|e| panic!("{e}"));
            n += 1;
        }
    }
    assert!(n >= 7);
}

#[test]
fn the_example_validates_and_is_the_defaults() {
    let text = waylay_scenario::example::text();
    let f = waylay_scenario::load_str("example.toml", &text).unwrap_or_else(|e| panic!("{e}\n{text}"));
    let empty = waylay_scenario::load_str("empty.toml", "").unwrap();
    assert_eq!(f.scenario, empty.scenario);
    assert_eq!(f.tune, empty.tune);
}
