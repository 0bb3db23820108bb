//! The loader against mutated files: whatever the text, it returns a scenario or a located
//! error, never a panic; and the error's position is inside the text.

use proptest::prelude::*;

fn shipped() -> Vec<String> {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut v: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    v.sort();
    let mut texts: Vec<String> = v.iter().map(|p| std::fs::read_to_string(p).unwrap()).collect();
    texts.push(waylay_scenario::example::text());
    texts
}

fn values() -> impl Strategy<Value = String> {
    prop_oneof![
        Just("-1".to_string()),
        Just("0".to_string()),
        Just("nan".to_string()),
        Just("-inf".to_string()),
        Just("1e308".to_string()),
        Just("9223372036854775807".to_string()),
        Just("99999999999999999999".to_string()),
        Just("\"x\"".to_string()),
        Just("\"\\u0000\"".to_string()),
        Just("[1, 2, 3, 4]".to_string()),
        Just("[]".to_string()),
        Just("{ kind = \"circle\" }".to_string()),
        Just("[[1, 2], [3]]".to_string()),
        Just("true".to_string()),
        Just("1979-05-27".to_string()),
        Just("{".to_string()),
        Just("[tune.swarm]".to_string()),
        Just("[[tune.params]]".to_string()),
        Just("kind = \"profile\"".to_string()),
        Just("lambda2_mode = \"state_dependent\"".to_string()),
        Just("mode = \"grid\"".to_string()),
        Just("[sweep]".to_string()),
        (-1e9f64..1e9).prop_map(|v| format!("{v}")),
        (0i64..2_000_000).prop_map(|v| format!("{v}")),
        "[a-z_]{1,12} = [0-9.e+-]{1,8}",
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 1500, ..ProptestConfig::default() })]

    #[test]
    fn mutated_files_never_panic(file in 0usize..64, line in 0usize..200, op in 0u8..6, value in values(), cut in 0usize..4000) {
        let texts = shipped();
        let text = &texts[file % texts.len()];
        let mut lines: Vec<String> = text.lines().map(String::from).collect();
        let i = line % lines.len().max(1);
        match op {
            0 => if let Some((k, _)) = lines[i].clone().split_once('=') { lines[i] = format!("{k}= {value}"); },
            1 => { lines.remove(i); }
            2 => { let l = lines[i].clone(); lines.insert(i, l); }
            3 => lines.insert(i, value.clone()),
            4 => lines[i] = value.clone(),
            _ => {}
        }
        let mut mutated = lines.join("\n");
        if op == 5 {
            let mut at = cut.min(mutated.len());
            while !mutated.is_char_boundary(at) { at -= 1; }
            mutated.truncate(at);
        }
        match waylay_scenario::load_str("m.toml", &mutated) {
            Ok(f) => prop_assert!(f.scenario.check().is_ok()),
            Err(e) => {
                prop_assert!(!e.message.is_empty());
                if let Some((l, c)) = e.position {
                    prop_assert!(l >= 1 && c >= 1 && l <= mutated.lines().count().max(1) + 1, "{e}");
                }
            }
        }
    }
}
