//! Every WGSL source of the Mission View parses and validates with naga (the compiler
//! wgpu itself runs, at the version wgpu 30 uses), with the entry points the pipelines
//! name; and a broken source does not, so the check has power. This runs without a GPU,
//! so a shader error is caught in every test run, not only where an adapter exists.

use glider_view::shaders::ALL;
use naga::valid::{Capabilities, ValidationFlags, Validator};

fn validate(name: &str, source: &str) -> Result<naga::Module, String> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| format!("{name}: {}", e.emit_to_string(source)))?;
    Validator::new(ValidationFlags::all(), Capabilities::empty())
        .validate(&module)
        .map_err(|e| format!("{name}: {e:?}"))?;
    Ok(module)
}

#[test]
fn every_shader_validates_with_its_entry_points() {
    for (name, source, vertex, fragment) in ALL {
        let module = validate(name, source).unwrap_or_else(|e| panic!("{e}"));
        for (entry, stage) in [
            (vertex, naga::ShaderStage::Vertex),
            (fragment, naga::ShaderStage::Fragment),
        ] {
            assert!(
                module.entry_points.iter().any(|e| e.name == entry && e.stage == stage),
                "{name}: no {stage:?} entry point `{entry}`"
            );
        }
    }
}

#[test]
fn a_broken_shader_is_refused() {
    let (name, source, ..) = ALL[0];
    // A type error: a vec3 where the function returns a vec4.
    let broken = format!("{source}\nfn broken() -> vec4<f32> {{ return vec3<f32>(0.0); }}\n");
    assert!(validate(name, &broken).is_err(), "naga must refuse a wrong return type");
    let unparsable = source.replacen("fn ", "fn fn ", 1);
    assert!(validate(name, &unparsable).is_err(), "naga must refuse a syntax error");
}
