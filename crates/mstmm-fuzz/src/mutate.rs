//! Mutators of model files: the example models and the documented snippets, changed at the
//! JSON level (fields deleted, duplicated, renamed or swapped; numbers made huge, tiny,
//! negative, zero, non-numbers; strings emptied, lengthened or replaced by other names; unknown
//! fields and `analysis` sections inserted) and at the text level (number tokens replaced by
//! `NaN`, `1e999` and other non-JSON spellings, bytes flipped, inserted, deleted, duplicated,
//! the text truncated), and random text from scratch.

use serde_json::{json, Value};

/// The seed texts: the three example models and the format documentation's snippets.
pub fn seeds() -> Vec<&'static str> {
    vec![
        include_str!("../../../examples/models/triple_beam_booster.json"),
        include_str!("../../../examples/models/two_beam_three_springs.json"),
        include_str!("../../../examples/models/core_three_boosters.json"),
        r#"{"name": "beam on a ground spring",
            "beams": [{"name": "beam", "start": "free", "end": "free",
                       "segments": [{"length": 4.0, "EI": 1.0e5, "mass_per_length": 10.0}]}],
            "springs": [{"name": "ground", "stiffness": 5.0e4, "a": {"beam": "beam", "x": 1.5}}],
            "masses": [{"name": "tip", "beam": "beam", "x": 4.0, "mass": 12.0, "rotary_inertia": 0.3}],
            "rotational_springs": [{"beam": "beam", "x": 0.0, "stiffness": 2.0e3}]}"#,
        r#"{"beams": [{"name": "upper", "start": "free", "end": "free",
                       "segments": [{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78}]},
                      {"name": "lower", "start": "pinned", "end": "pinned",
                       "segments": [{"length": 1.0, "EI": 166.67, "mass_per_length": 0.78, "axial_force": 666.68}]}],
            "springs": [{"name": "k1", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.2}, "b": {"beam": "lower", "x": 0.2}},
                        {"name": "k2", "stiffness": 16667.0, "a": {"beam": "upper", "x": 0.5}, "b": {"beam": "lower", "x": 0.5}}],
            "analysis": {"root": {"beam": "lower", "end": "start"}, "cuts": [{"spring": "k2", "end": "a"}]}}"#,
    ]
}

#[derive(Debug, Clone)]
enum Seg {
    Key(String),
    Index(usize),
}

fn walk(v: &Value, path: &mut Vec<Seg>, out: &mut Vec<Vec<Seg>>) {
    out.push(path.clone());
    match v {
        Value::Object(m) => {
            for (k, x) in m {
                path.push(Seg::Key(k.clone()));
                walk(x, path, out);
                path.pop();
            }
        }
        Value::Array(a) => {
            for (i, x) in a.iter().enumerate() {
                path.push(Seg::Index(i));
                walk(x, path, out);
                path.pop();
            }
        }
        _ => {}
    }
}

fn at<'a>(v: &'a mut Value, path: &[Seg]) -> Option<&'a mut Value> {
    let mut cur = v;
    for s in path {
        cur = match (s, cur) {
            (Seg::Key(k), Value::Object(m)) => m.get_mut(k)?,
            (Seg::Index(i), Value::Array(a)) => a.get_mut(*i)?,
            _ => return None,
        };
    }
    Some(cur)
}

fn strings(v: &Value, out: &mut Vec<String>) {
    match v {
        Value::String(s) => out.push(s.clone()),
        Value::Object(m) => m.values().for_each(|x| strings(x, out)),
        Value::Array(a) => a.iter().for_each(|x| strings(x, out)),
        _ => {}
    }
}

const KEYS: [&str; 22] = [
    "name",
    "beams",
    "springs",
    "masses",
    "rotational_springs",
    "analysis",
    "start",
    "end",
    "segments",
    "thrust",
    "length",
    "EI",
    "mass_per_length",
    "axial_force",
    "stiffness",
    "a",
    "b",
    "beam",
    "x",
    "mass",
    "rotary_inertia",
    "root",
];
const WORDS: [&str; 12] = [
    "free", "pinned", "clamped", "sliding", "FREE", "a", "b", "start", "end", "", "cuts", "spring",
];

fn odd_number(rng: &mut fastrand::Rng, x: f64) -> Value {
    match rng.usize(0..16) {
        0 => json!(0.0),
        1 => json!(-x),
        2 => json!(x * 1e300),
        3 => json!(f64::MAX),
        4 => json!(-f64::MAX),
        5 => json!(5e-324),
        6 => json!(x * (1.0 + 1e-15)),
        7 => json!(u64::MAX),
        8 => json!(i64::MIN),
        9 => json!(x * 1e-300),
        10 => json!("NaN"),
        11 => json!("Infinity"),
        12 => Value::Null,
        13 => json!([x]),
        14 => json!(x * 1e9),
        _ => json!(-0.0),
    }
}

fn odd_value(rng: &mut fastrand::Rng, names: &[String]) -> Value {
    match rng.usize(0..8) {
        0 => json!(names.get(rng.usize(0..names.len().max(1))).cloned().unwrap_or_default()),
        1 => json!(WORDS[rng.usize(0..WORDS.len())]),
        2 => json!("x".repeat(rng.usize(0..3000))),
        3 => json!("ünïcödé \u{1F680} \u{0}"),
        4 => json!({}),
        5 => json!([]),
        6 => json!(true),
        _ => json!(rng.f64() * 100.0 - 50.0),
    }
}

fn mutate_value(rng: &mut fastrand::Rng, v: &mut Value) {
    let mut paths = Vec::new();
    walk(v, &mut Vec::new(), &mut paths);
    let mut names = Vec::new();
    strings(v, &mut names);
    let path = paths[rng.usize(0..paths.len())].clone();
    let op = rng.usize(0..10);
    // Operations on the parent container of `path`.
    if op < 3 && !path.is_empty() {
        let (last, parent) = path.split_last().expect("non-empty");
        let Some(p) = at(v, parent) else { return };
        match (op, last, p) {
            (0, Seg::Key(k), Value::Object(m)) => {
                m.remove(k);
            }
            (0, Seg::Index(i), Value::Array(a)) => {
                a.remove(*i);
            }
            (1, Seg::Index(i), Value::Array(a)) => {
                let x = a[*i].clone();
                let j = rng.usize(0..=a.len());
                a.insert(j, x);
            }
            (1, Seg::Key(k), Value::Object(m)) => {
                // Rename the key (unknown or another known field).
                if let Some(x) = m.remove(k) {
                    let new = if rng.bool() {
                        KEYS[rng.usize(0..KEYS.len())].to_string()
                    } else {
                        format!("{k}x")
                    };
                    m.insert(new, x);
                }
            }
            (_, _, Value::Object(m)) => {
                m.insert(KEYS[rng.usize(0..KEYS.len())].to_string(), odd_value(rng, &names));
            }
            (_, _, Value::Array(a)) => {
                a.clear();
            }
            _ => {}
        }
        return;
    }
    let Some(node) = at(v, &path) else { return };
    let (number, is_string, is_object) = (node.as_f64(), node.is_string(), node.is_object());
    match op {
        3..=6 if number.is_some() => {
            let x = number.unwrap_or(1.0);
            *node = odd_number(rng, x);
        }
        3..=5 if is_string => {
            *node = odd_value(rng, &names);
        }
        7 if is_object => {
            let beam = names.get(rng.usize(0..names.len().max(1))).cloned().unwrap_or_default();
            let spring = names.get(rng.usize(0..names.len().max(1))).cloned().unwrap_or_default();
            if let Value::Object(m) = node {
                m.insert(
                    "analysis".into(),
                    json!({"root": {"beam": beam, "end": if rng.bool() {"start"} else {"end"}},
                           "cuts": [{"spring": spring, "end": if rng.bool() {"a"} else {"b"}}]}),
                );
            }
        }
        8 if is_object => {
            // Attachment far off the beam, or a negative length.
            if let Value::Object(m) = node {
                for key in ["x", "length", "stiffness", "mass", "EI"] {
                    if let Some(x) = m.get_mut(key) {
                        let f = x.as_f64().unwrap_or(1.0);
                        *x = json!(if rng.bool() { -f } else { f * 1e6 });
                    }
                }
            }
        }
        _ => {
            // Replace by another subtree (or an odd value).
            let replacement = if rng.bool() {
                let other = paths[rng.usize(0..paths.len())].clone();
                let mut copy = v.clone();
                at(&mut copy, &other).map(|x| x.clone()).unwrap_or(Value::Null)
            } else {
                odd_value(rng, &names)
            };
            if let Some(n) = at(v, &path) {
                *n = replacement;
            }
        }
    }
}

const NUMBER_TEXTS: [&str; 14] = [
    "1e999",
    "-1e999",
    "NaN",
    "Infinity",
    "-Infinity",
    "-0",
    "00",
    "1.",
    ".5",
    "0x1F",
    "1e-400",
    "123456789012345678901234567890",
    "+1",
    "1e+",
];

fn mutate_text(rng: &mut fastrand::Rng, text: &mut Vec<u8>) {
    if text.is_empty() {
        text.push(b'{');
        return;
    }
    let n = text.len();
    match rng.usize(0..7) {
        0 => {
            // Replace one number token.
            let starts: Vec<usize> = (0..n)
                .filter(|&i| {
                    text[i].is_ascii_digit() && (i == 0 || !text[i - 1].is_ascii_alphanumeric() && text[i - 1] != b'.')
                })
                .collect();
            if let Some(&s) = starts.get(rng.usize(0..starts.len().max(1))) {
                let mut e = s;
                while e < n && (text[e].is_ascii_digit() || matches!(text[e], b'.' | b'e' | b'E' | b'+' | b'-')) {
                    e += 1;
                }
                let rep = NUMBER_TEXTS[rng.usize(0..NUMBER_TEXTS.len())].as_bytes();
                text.splice(s..e, rep.iter().copied());
            }
        }
        1 => {
            let i = rng.usize(0..n);
            text[i] ^= 1 << rng.u32(0..8);
        }
        2 => {
            let i = rng.usize(0..=n);
            let pool: &[u8] = b"{}[]\",:0123456789.eE-+ \\nulltruefalse";
            let bytes: Vec<u8> = (0..rng.usize(1..8)).map(|_| pool[rng.usize(0..pool.len())]).collect();
            text.splice(i..i, bytes);
        }
        3 => {
            let i = rng.usize(0..n);
            let j = (i + rng.usize(1..64)).min(n);
            text.drain(i..j);
        }
        4 => {
            let i = rng.usize(0..n);
            let j = (i + rng.usize(1..256)).min(n);
            let copy: Vec<u8> = text[i..j].to_vec();
            let k = rng.usize(0..=n);
            text.splice(k..k, copy);
        }
        5 => text.truncate(rng.usize(0..n)),
        _ => {
            let i = rng.usize(0..n);
            text[i] = rng.u8(..);
        }
    }
}

/// Random text: raw bytes (decoded lossily), or a soup of JSON tokens and model keys.
pub fn random_text(rng: &mut fastrand::Rng) -> String {
    let len = rng.usize(0..400);
    if rng.bool() {
        let bytes: Vec<u8> = (0..len).map(|_| rng.u8(..)).collect();
        String::from_utf8_lossy(&bytes).into_owned()
    } else {
        let tokens = [
            "{",
            "}",
            "[",
            "]",
            ",",
            ":",
            "\"beams\"",
            "\"segments\"",
            "\"name\"",
            "\"length\"",
            "\"EI\"",
            "\"mass_per_length\"",
            "\"start\"",
            "\"free\"",
            "1",
            "-1",
            "0.5",
            "1e308",
            "null",
            "true",
            "\"b\"",
        ];
        (0..len / 4)
            .map(|_| tokens[rng.usize(0..tokens.len())])
            .collect::<Vec<_>>()
            .join("")
    }
}

/// A mutated model file: a seed with 1 to 4 JSON-level mutations and, sometimes, 1 to 3 text
/// mutations; one case in ten is random text.
pub fn mutated(rng: &mut fastrand::Rng) -> String {
    if rng.usize(0..10) == 0 {
        return random_text(rng);
    }
    let seeds = seeds();
    let seed = seeds[rng.usize(0..seeds.len())];
    let mut v: Value = serde_json::from_str(seed).expect("the seeds are valid JSON");
    for _ in 0..rng.usize(1..=4) {
        mutate_value(rng, &mut v);
    }
    let text = if rng.bool() {
        serde_json::to_string(&v)
    } else {
        serde_json::to_string_pretty(&v)
    }
    .expect("a Value serialises");
    if rng.usize(0..3) == 0 {
        let mut bytes = text.into_bytes();
        for _ in 0..rng.usize(1..=3) {
            mutate_text(rng, &mut bytes);
        }
        String::from_utf8_lossy(&bytes).into_owned()
    } else {
        text
    }
}

/// A model file with only numeric changes: a seed's structure (one of `seeds`) is kept and one to three
/// numbers are scaled by `10^k`, `k` in `[−2, 2]` (or negated / zeroed rarely), so that most
/// results still validate and can be solved.
pub fn mutated_numbers(rng: &mut fastrand::Rng, seeds: &[&str]) -> String {
    let seed = seeds[rng.usize(0..seeds.len())];
    let mut v: Value = serde_json::from_str(seed).expect("the seeds are valid JSON");
    let mut paths = Vec::new();
    walk(&v, &mut Vec::new(), &mut paths);
    let numeric: Vec<Vec<Seg>> = paths
        .into_iter()
        .filter(|p| {
            let mut c = v.clone();
            at(&mut c, p).map(|x| x.is_number()).unwrap_or(false)
        })
        .collect();
    for _ in 0..rng.usize(1..=3) {
        let p = &numeric[rng.usize(0..numeric.len())];
        if let Some(x) = at(&mut v, p) {
            let f = x.as_f64().unwrap_or(1.0);
            *x = match rng.usize(0..20) {
                0 => json!(-f),
                1 => json!(0.0),
                _ => json!(f * 10f64.powi(rng.i32(-2..=2))),
            };
        }
    }
    serde_json::to_string(&v).expect("a Value serialises")
}
