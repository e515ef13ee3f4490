// What the `bundled` build reads from the meson files: the project version,
// the library's source list and the version header made from its template.
// Plain text functions, shared by build/bundled.rs and tests/bundled_meson.rs.

/// The `version: 'X.Y.Z'` of meson.build's project() call.
pub fn project_version(meson: &str) -> Result<[u32; 3], String> {
    let err = || "no `version: 'X.Y.Z'` in the project() call of meson.build".to_string();
    let call = &meson[meson.find("project(").ok_or_else(err)?..];
    let call = &call[..call.find(')').ok_or_else(err)?];
    let after = &call[call.find("version").ok_or_else(err)? + "version".len()..];
    let after = after.trim_start().strip_prefix(':').map(str::trim_start).and_then(|a| a.strip_prefix('\''));
    let after = after.ok_or_else(err)?;
    let text = &after[..after.find('\'').ok_or_else(err)?];
    let parts: Vec<Option<u32>> = text.split('.').map(|p| p.parse().ok()).collect();
    match parts[..] {
        [Some(a), Some(b), Some(c)] => Ok([a, b, c]),
        _ => Err(format!("meson.build's project version {text:?} is not X.Y.Z")),
    }
}

/// The quoted names inside `isocast_sources = files( ... )`, comments skipped.
pub fn library_sources(meson: &str) -> Result<Vec<String>, String> {
    let err = || "no `isocast_sources = files(...)` in meson.build".to_string();
    let code: Vec<&str> = meson.lines().map(|l| l.split('#').next().unwrap()).collect();
    let code = code.join("\n");
    let mut rest = code.as_str();
    let args = loop {
        let at = rest.find("isocast_sources").ok_or_else(err)?;
        let after = rest[at + "isocast_sources".len()..].trim_start();
        if let Some(call) = after.strip_prefix('=').map(str::trim_start).and_then(|r| r.strip_prefix("files(")) {
            break &call[..call.find(')').ok_or_else(err)?];
        }
        rest = &rest[at + 1..];
    };
    // 'a', 'b', ...: the odd pieces between quotes are the names.
    let names: Vec<String> = args.split('\'').skip(1).step_by(2).map(str::to_string).collect();
    if names.is_empty() {
        return Err("meson.build's isocast_sources is empty".into());
    }
    Ok(names)
}

/// meson's configure_file() of include/isocast/isocast_version.h.in with the
/// configuration of include/isocast/meson.build.
pub fn version_header(template: &str, v: [u32; 3]) -> Result<String, String> {
    let text = template
        .replace("@ISOCAST_VERSION_MAJOR@", &v[0].to_string())
        .replace("@ISOCAST_VERSION_MINOR@", &v[1].to_string())
        .replace("@ISOCAST_VERSION_PATCH@", &v[2].to_string())
        .replace("@ISOCAST_VERSION@", &format!("{}.{}.{}", v[0], v[1], v[2]));
    // A variable the template gained (and meson fills in) must be added here too.
    let mut pieces = text.split('@').skip(1);
    while let Some(name) = pieces.next() {
        if !name.is_empty() && name.bytes().all(|b| b.is_ascii_uppercase() || b.is_ascii_digit() || b == b'_') {
            return Err(format!("isocast_version.h.in uses @{name}@, which build/meson.rs does not set"));
        }
        pieces.next();
    }
    Ok(text)
}
