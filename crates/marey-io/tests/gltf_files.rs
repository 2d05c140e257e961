//! Every glTF file of ../shared/data loads, or fails with a clear error; none panics.
mod common;

#[test]
fn every_gltf_file_loads_or_fails_clearly() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let files = common::files_with(&data, &["gltf", "glb"]);
    assert!(files.len() >= 60, "found only {} glTF files", files.len());
    let mut failed = Vec::new();
    for f in &files {
        let r = std::panic::catch_unwind(|| marey_io::load(f));
        let rel = f.strip_prefix(&data).unwrap().display().to_string();
        match r {
            Err(_) => panic!("{rel}: panicked"),
            Ok(Ok(s)) => println!(
                "OK   {rel}: {} nodes, {} clips, {} skins, {} warnings {:?}",
                s.skeleton.num_joints(),
                s.clips.len(),
                s.skins.len(),
                s.warnings.len(),
                s.warnings.iter().take(2).collect::<Vec<_>>()
            ),
            Ok(Err(e)) => {
                println!("ERR  {rel}: {e}");
                failed.push(rel);
            }
        }
    }
    println!("{} failed of {}", failed.len(), files.len());
    // Every sample model and every other real file loads; only the peers' negative tests fail.
    for f in &failed {
        assert!(f.starts_with("peer-tests/"), "{f} failed to load");
    }
}

/// The validator's test files: those its report finds valid load; those with errors are rejected
/// or accepted with a warning.
#[test]
fn validator_cases_are_rejected_or_warned() {
    let Some(data) = common::data_dir() else {
        return;
    };
    let dir = data.join("peer-tests/gltf-validator");
    let files = common::files_with(&dir, &["gltf", "glb"]);
    assert!(files.len() >= 40);
    for f in &files {
        let report_path = f.with_file_name(format!(
            "{}.report.json",
            f.file_name().unwrap().to_string_lossy()
        ));
        let report: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&report_path).unwrap()).unwrap();
        let errors = report["issues"]["numErrors"].as_u64().unwrap();
        let codes: Vec<&str> = report["issues"]["messages"]
            .as_array()
            .unwrap()
            .iter()
            .filter_map(|m| m["code"].as_str())
            .collect();
        match marey_io::load(f) {
            Ok(s) => assert!(
                errors == 0 || !s.warnings.is_empty(),
                "{}: accepted silently, but the validator finds {codes:?}",
                f.display()
            ),
            Err(e) => {
                assert!(
                    errors > 0,
                    "{}: the validator accepts it, marey refuses: {e}",
                    f.display()
                );
                // The message names the file.
                assert!(
                    e.to_string()
                        .contains(&*f.file_name().unwrap().to_string_lossy()),
                    "{e}"
                );
            }
        }
    }
}
