//! Packaging an interface file as a hostile or careless user writes one: what no model description
//! can carry is refused by its field, every accepted value is the one the descriptions declare,
//! and the GUID covers every field of the file but its comments and layout.

use std::path::{Path, PathBuf};

use learning_controller::package;

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn pendubot() -> String {
    std::fs::read_to_string(root().join("interfaces/pendubot.toml")).unwrap()
}

/// The shipped interface files and those of the test plants.
fn interfaces() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = ["interfaces", "tests/python/plants"]
        .iter()
        .flat_map(|dir| std::fs::read_dir(root().join(dir)).unwrap())
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    assert!(files.len() >= 7, "{files:?}");
    files
}

fn guid(xml: &str) -> &str {
    xml.split("guid=\"").nth(1).and_then(|s| s.split('"').next()).expect("a guid")
}

#[test]
fn every_field_of_the_file_is_in_the_guid_and_its_comments_and_layout_are_not() {
    for file in interfaces() {
        let text = std::fs::read_to_string(&file).unwrap();
        let own = package(&text).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        let own = guid(&own.fmi2).to_owned();
        // The same file without its comments, with its keys in another order and other spacing.
        let table: toml::Table = toml::from_str(&text).unwrap();
        let plain = toml::to_string(&table).unwrap();
        assert_ne!(plain, text);
        assert_eq!(guid(&package(&plain).unwrap().fmi2), own, "{}: layout", file.display());
        let edits = plant_interface::field_edits(&text).unwrap();
        let mut accepted = 0;
        for (field, edited) in &edits {
            let Ok(other) = package(edited) else { continue };
            accepted += 1;
            assert_ne!(guid(&other.fmi2), own, "{}: {field} changed, the GUID did not", file.display());
            assert!(other.fmi3.contains(&format!("instantiationToken=\"{}\"", guid(&other.fmi2))));
        }
        // Names that gain a character, scales, bounds, limits, the period and the options are accepted.
        assert!(accepted * 4 >= edits.len() * 3, "{}: {accepted} of {} edits packaged", file.display(), edits.len());
    }
}

#[test]
fn the_scale_and_the_failure_bound_that_no_description_shows_change_the_guid() {
    let text = pendubot();
    let own = package(&text).unwrap();
    for (from, to) in [
        ("scale = 4.1887902047863905 # 240 deg/s", "scale = 4.2"),
        ("failure_bound = 0.20943951023931956", "failure_bound = 0.2"),
    ] {
        let other = package(&text.replacen(from, to, 1)).unwrap();
        assert_eq!(other.fmi2.matches("<ScalarVariable").count(), own.fmi2.matches("<ScalarVariable").count());
        assert_ne!(guid(&other.fmi2), guid(&own.fmi2), "{to}");
    }
}

#[test]
fn what_no_model_description_can_carry_is_refused_by_its_field() {
    let base = pendubot();
    for (from, to, message) in [
        ("name = \"q1\"", "name = \"time\"", "states[0]: name 'time' is FMI 3.0's independent variable"),
        ("name = \"tau\"", "name = \"time\"", "actuators[0]: name 'time' is FMI 3.0's independent variable"),
        ("input = \"r\"", "input = \"time\"", "failure.input: name 'time' is FMI 3.0's independent variable"),
        (
            "description = \"Angle of link 1 from upright\"",
            "description = \"Angle\\u0000\"",
            "states[0] (q1).description holds U+0000 at character 6",
        ),
        (
            "description = \"Torque on joint 1\"",
            "description = \"Torque \\uFFFE\"",
            "actuators[0] (tau).description holds U+FFFE",
        ),
        ("unit = \"rad/s\"", "unit = \"rad\\u0007s\"", "states[1] (dq1).unit holds U+0007"),
        (
            "description = \"Two-link arm",
            "description = \"Two\\nlink arm",
            "plant.description holds U+000A at character 4",
        ),
    ] {
        assert!(base.contains(from), "{from}");
        let e = package(&base.replacen(from, to, 1)).err().unwrap_or_else(|| panic!("{to} is packaged"));
        assert!(e.contains(message), "{to}: {e}");
    }
    // XML's own characters and text beyond ASCII are written escaped, and read back as given.
    let quoted = "Torque <on> \"joint\" 1 & 'so on', 扭矩 ≤ 0.5 N·m";
    let literal = format!("description = '''{quoted}'''");
    let xml = package(&base.replacen("description = \"Torque on joint 1\"", &literal, 1)).unwrap().fmi2;
    let start = xml.find("name=\"tau\"").unwrap();
    let description = xml[start..].split("description=\"").nth(1).unwrap().split('"').next().unwrap();
    let unescaped = description
        .replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&quot;", "\"")
        .replace("&apos;", "'")
        .replace("&amp;", "&");
    assert!(unescaped.starts_with(quoted), "{description}");
}

#[test]
fn integers_beyond_the_fmus_int32_are_refused_and_the_largest_is_declared_as_written() {
    let base = pendubot();
    for (options, message) in [
        ("seed = 2147483648", "learner.options.seed: 2147483648 is beyond the range of the FMU's Int32"),
        ("seed = 0\nlqr_every = 4294967301", "learner.options.lqr_every: 4294967301 is beyond the range"),
        ("seed = 0\nlqr_r = 9007199254740993", "learner.options.lqr_r: 9007199254740993 has no exact double"),
    ] {
        let e = package(&base.replacen("seed = 0", options, 1)).err().unwrap();
        assert!(e.contains(message), "{options}: {e}");
    }
    let xml = package(&base.replacen("seed = 0", "seed = 2147483647\nlqr_every = 2147483647", 1)).unwrap().fmi2;
    for name in ["seed", "lqr_every"] {
        let start = xml.find(&format!("name=\"{name}\"")).unwrap();
        let integer = &xml[start..][xml[start..].find("<Integer").unwrap()..];
        assert!(integer[..integer.find("/>").unwrap()].contains("start=\"2147483647\""), "{name}: {integer}");
    }
}
