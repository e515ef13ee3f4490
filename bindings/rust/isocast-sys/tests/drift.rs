//! The raw declarations in src/lib.rs checked against include/isocast/isocast.h.
//!
//! The header is the contract.  This test reads it (a small tokenizer and
//! declaration parser: the header's style is regular, and anything the parser
//! does not understand is a failure, not a skip) and reads src/lib.rs as text,
//! then compares:
//!
//!  - the ISOCAST_API functions: the same names both ways, and for each one the
//!    return type and the parameter types translated from C to Rust;
//!  - every `typedef struct`: opaque ones are opaque, the others `#[repr(C)]`
//!    with the same fields in the same order with the translated types;
//!  - every `typedef enum`: `pub type E = c_int;` and one `pub const` per
//!    enumerator with the same value, and no constant the header lacks;
//!  - the callback typedefs, translated the same way;
//!  - the LP64 sizes, alignments and offsets of every struct (the numbers come
//!    from the C compiler; tests/test_abi_layout.c pins the same ones);
//!  - MAJOR.MINOR of meson.build's project version against the Rust constants;
//!  - that every declared function resolves at link time (`all_symbols_link`
//!    takes the address of each one), and (`nm`) that the linked library
//!    defines exactly the declared set.
//!
//! ISOCAST_HEADER may point at another isocast.h (e.g. an installed one).
use std::collections::{BTreeMap, BTreeSet};
use std::path::PathBuf;

// ------------------------------------------------------------------ inputs ---

fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../..")
}

fn header_text() -> String {
    let path = std::env::var_os("ISOCAST_HEADER")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo_root().join("include/isocast/isocast.h"));
    std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read the C header {} ({e}); set ISOCAST_HEADER", path.display()))
}

fn rust_text() -> &'static str {
    include_str!("../src/lib.rs")
}

// --------------------------------------------------------------- tokenizer ---

/// Identifiers, numbers, string literals and single punctuation characters
/// (`->`, `::` and `<<` kept whole, so that a shift is never taken for brackets).
fn tokenize(s: &str) -> Vec<String> {
    let b = s.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        let c = b[i] as char;
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_alphanumeric() || c == '_' {
            let st = i;
            while i < b.len() && ((b[i] as char).is_ascii_alphanumeric() || b[i] == b'_') {
                i += 1;
            }
            out.push(s[st..i].to_string());
        } else if c == '"' {
            let st = i;
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
            out.push(s[st..i.min(b.len())].to_string());
        } else if (c == '-' && b.get(i + 1) == Some(&b'>'))
            || (c == ':' && b.get(i + 1) == Some(&b':'))
            || (c == '<' && b.get(i + 1) == Some(&b'<'))
        {
            out.push(s[i..i + 2].to_string());
            i += 2;
        } else {
            out.push(c.to_string());
            i += 1;
        }
    }
    out
}

fn strip_c_comments(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    let mut rest = s;
    loop {
        let block = rest.find("/*");
        let line = rest.find("//");
        match (block, line) {
            (Some(b), l) if l.map_or(true, |l| b < l) => {
                out.push_str(&rest[..b]);
                let end = rest[b + 2..].find("*/").expect("unterminated comment in the header");
                out.push(' ');
                rest = &rest[b + 2 + end + 2..];
            }
            (_, Some(l)) => {
                out.push_str(&rest[..l]);
                rest = rest[l..].find('\n').map_or("", |n| &rest[l + n..]);
            }
            _ => {
                out.push_str(rest);
                return out;
            }
        }
    }
}

/// Drops preprocessor lines, and the C++-only branches of `#ifdef __cplusplus`.
/// Other conditionals keep every branch (in this header they hold only
/// `#define`s, which are dropped anyway).
fn preprocess(s: &str) -> String {
    let mut out = String::new();
    let mut stack: Vec<(bool, bool)> = Vec::new(); // (is __cplusplus, in the C++ branch)
    let mut lines = s.lines();
    while let Some(mut line) = lines.next() {
        let mut joined;
        let t = line.trim_start();
        if let Some(directive) = t.strip_prefix('#') {
            joined = directive.to_string();
            while line.trim_end().ends_with('\\') {
                line = lines.next().unwrap_or("");
                joined.push_str(line);
            }
            let words: Vec<&str> = joined.split_whitespace().collect();
            match words.first().copied() {
                Some("ifdef") => stack.push((words.get(1) == Some(&"__cplusplus"), true)),
                Some("if") | Some("ifndef") => stack.push((false, false)),
                Some("else") | Some("elif") => {
                    if let Some(top) = stack.last_mut() {
                        top.1 = false;
                    }
                }
                Some("endif") => {
                    stack.pop();
                }
                _ => {}
            }
            continue;
        }
        if stack.iter().any(|&(cxx, in_cxx)| cxx && in_cxx) {
            continue;
        }
        out.push_str(line);
        out.push('\n');
    }
    out
}

// ------------------------------------------------------------------ C side ---

#[derive(Default, Debug)]
struct CApi {
    functions: BTreeMap<String, (String, Vec<String>)>, // name -> (return, param types), Rust spelling
    structs: BTreeMap<String, Vec<(String, String)>>,   // name -> [(field, Rust type)]
    opaque: BTreeSet<String>,
    enums: BTreeMap<String, Vec<(String, i64)>>,
    fn_types: BTreeMap<String, (String, Vec<String>)>,
}

/// The Rust spelling of a C type: `base_tokens` are the type specifiers and
/// qualifiers before the declarator, `stars` the declarator's `*` and `const`.
fn c_type_to_rust(base_tokens: &[String], stars: &[String], array: Option<&str>) -> String {
    let base_const = base_tokens.iter().any(|t| t == "const");
    let base: Vec<&str> = base_tokens.iter().map(String::as_str).filter(|t| *t != "const").collect();
    let levels = stars.iter().filter(|t| *t == "*").count();
    let named = match base.as_slice() {
        ["void"] if levels == 0 => "()".to_string(),
        ["void"] => "c_void".to_string(),
        ["char"] => "c_char".to_string(),
        ["int"] => "c_int".to_string(),
        ["float"] => "f32".to_string(),
        ["double"] => "f64".to_string(),
        ["size_t"] => "usize".to_string(),
        ["uint8_t"] => "u8".to_string(),
        ["int8_t"] => "i8".to_string(),
        ["uint16_t"] => "u16".to_string(),
        ["int16_t"] => "i16".to_string(),
        ["uint32_t"] => "u32".to_string(),
        ["int32_t"] => "i32".to_string(),
        ["uint64_t"] => "u64".to_string(),
        ["int64_t"] => "i64".to_string(),
        [name] if name.starts_with("isocast_") => name.to_string(),
        other => panic!("the drift test does not know the C type {other:?}: teach c_type_to_rust"),
    };
    // Pointer levels from the innermost out: level k is `*const` when the
    // object it points at (the base, or pointer level k-1) is const.
    let mut pointee_const = base_const;
    let mut ty = named;
    let mut iter = stars.iter().peekable();
    while let Some(t) = iter.next() {
        assert_eq!(t, "*", "unexpected token {t:?} in a declarator");
        ty = format!("*{} {ty}", if pointee_const { "const" } else { "mut" });
        pointee_const = false;
        while iter.peek().is_some_and(|t| *t == "const") {
            iter.next();
            pointee_const = true;
        }
    }
    let ty = match array {
        Some(n) => format!("[{ty}; {n}]"),
        None => ty,
    };
    norm(&ty)
}

/// One parameter or field declaration: `const T * * name [N]`.
/// Returns (name, Rust type); name is "" for an unnamed parameter.
fn c_declaration(tokens: &[String]) -> (String, String) {
    let mut array = None;
    let mut t = tokens;
    if t.len() >= 3 && t[t.len() - 1] == "]" {
        assert_eq!(t[t.len() - 3], "[", "array declarator {tokens:?}");
        array = Some(t[t.len() - 2].as_str());
        t = &t[..t.len() - 3];
    }
    // Base: up to the first `*`; the name, if any, is the last identifier after
    // the stars (or the last base token when there are no stars and >1 tokens).
    let first_star = t.iter().position(|x| x == "*").unwrap_or(t.len());
    let (mut base, mut rest) = (t[..first_star].to_vec(), t[first_star..].to_vec());
    let mut name = String::new();
    if let Some(last) = rest.last() {
        if last != "*" && last != "const" {
            name = rest.pop().unwrap();
        }
    } else if base.iter().filter(|x| *x != "const").count() > 1 {
        name = base.pop().unwrap();
    }
    (name, c_type_to_rust(&base, &rest, array))
}

fn split_top(tokens: &[String], sep: &str) -> Vec<Vec<String>> {
    let mut out = vec![Vec::new()];
    let mut depth = 0i32;
    for t in tokens {
        match t.as_str() {
            "(" | "[" | "{" | "<" => depth += 1,
            ")" | "]" | "}" | ">" => depth -= 1,
            _ => {}
        }
        if depth == 0 && t == sep {
            out.push(Vec::new());
        } else {
            out.last_mut().unwrap().push(t.clone());
        }
    }
    if out.last().is_some_and(Vec::is_empty) {
        out.pop();
    }
    out
}

fn c_params(tokens: &[String]) -> Vec<String> {
    if tokens.len() == 1 && tokens[0] == "void" {
        return Vec::new();
    }
    split_top(tokens, ",").iter().map(|p| c_declaration(p).1).collect()
}

/// The index of the `)` matching the `(` at `open`.
fn matching(tokens: &[String], open: usize) -> usize {
    let (o, c) = match tokens[open].as_str() {
        "(" => ("(", ")"),
        "{" => ("{", "}"),
        "<" => ("<", ">"),
        other => panic!("not an opening bracket: {other}"),
    };
    let mut depth = 0;
    for (i, t) in tokens.iter().enumerate().skip(open) {
        if t == o {
            depth += 1;
        } else if t == c {
            depth -= 1;
            if depth == 0 {
                return i;
            }
        }
    }
    panic!("unbalanced {o}");
}

fn parse_header(text: &str) -> CApi {
    let tokens = tokenize(&preprocess(&strip_c_comments(text)));
    let mut api = CApi::default();
    // Split into top-level declarations at `;` outside braces.
    let mut decls = Vec::new();
    let (mut cur, mut depth) = (Vec::new(), 0);
    for t in tokens {
        match t.as_str() {
            "{" => depth += 1,
            "}" => depth -= 1,
            _ => {}
        }
        if depth == 0 && t == ";" {
            decls.push(std::mem::take(&mut cur));
        } else {
            cur.push(t);
        }
    }
    assert!(cur.is_empty(), "trailing tokens in the header: {cur:?}");

    for d in decls {
        let ds: Vec<&str> = d.iter().map(String::as_str).collect();
        match ds.as_slice() {
            ["typedef", "struct", a, b] if a == b => {
                api.opaque.insert(a.to_string());
            }
            ["typedef", "struct", name, "{", .., "}", alias] => {
                assert_eq!(name, alias, "struct tag and typedef differ");
                let body = &d[4..d.len() - 2];
                let mut fields = Vec::new();
                for field in split_top(body, ";") {
                    // `T a, *b, c[3]`: the base is the tokens before the first declarator.
                    let decls = split_top(&field, ",");
                    let (first_name, first_ty) = c_declaration(&decls[0]);
                    fields.push((first_name.clone(), first_ty));
                    let name_at = decls[0].iter().rposition(|t| *t == first_name).unwrap();
                    let base: Vec<String> = decls[0][..name_at].iter().take_while(|t| *t != "*").cloned().collect();
                    for more in &decls[1..] {
                        let mut full = base.clone();
                        full.extend(more.iter().cloned());
                        fields.push(c_declaration(&full));
                    }
                }
                api.structs.insert(name.to_string(), fields);
            }
            ["typedef", "enum", name, "{", .., "}", alias] => {
                assert_eq!(name, alias, "enum tag and typedef differ");
                let mut next = 0i64;
                let mut values = Vec::new();
                for e in split_top(&d[4..d.len() - 2], ",") {
                    let v = if e.len() > 1 {
                        assert_eq!(e[1], "=", "enumerator {e:?}");
                        eval_int(&e[2..]).unwrap_or_else(|| panic!("enumerator value {:?}", e[2..].concat()))
                    } else {
                        next
                    };
                    values.push((e[0].clone(), v));
                    next = v + 1;
                }
                api.enums.insert(name.to_string(), values);
            }
            ["typedef", .., ")"] => {
                // typedef R (*name)(params)
                let open = d.iter().position(|t| t == "(").unwrap();
                assert_eq!(d[open + 1], "*", "function pointer typedef {ds:?}");
                let name = d[open + 2].clone();
                let close = open + 3;
                assert_eq!(d[close], ")");
                let ret = c_declaration(&d[1..open]).1;
                api.fn_types.insert(name, (ret, c_params(&d[close + 2..d.len() - 1])));
            }
            ["ISOCAST_API", ..] => {
                let open = d.iter().position(|t| t == "(").expect("function without (");
                assert_eq!(matching(&d, open), d.len() - 1, "unexpected tokens after {ds:?}");
                let name = d[open - 1].clone();
                assert!(name.starts_with("isocast_"), "exported name {name}");
                let ret = c_type_to_rust(
                    &d[1..open - 1].iter().take_while(|t| *t != "*").cloned().collect::<Vec<_>>(),
                    &d[1..open - 1].iter().skip_while(|t| *t != "*").cloned().collect::<Vec<_>>(),
                    None,
                );
                let prev = api.functions.insert(name.clone(), (ret, c_params(&d[open + 1..d.len() - 1])));
                assert!(prev.is_none(), "{name} declared twice");
            }
            ["extern", "\"C\"", ..] => panic!("extern \"C\" outside #ifdef __cplusplus"),
            other => panic!("the drift test does not understand this declaration: {other:?}"),
        }
    }
    api
}

/// The value of an integer constant expression as the header and src/lib.rs
/// write them: literals (decimal or hex, C suffixes allowed), unary `-`,
/// parentheses, `<<` and `|`.  None for anything else.
fn eval_int(tokens: &[String]) -> Option<i64> {
    fn literal(t: &str) -> Option<i64> {
        let t = t.trim_end_matches(['u', 'U', 'l', 'L']);
        match t.strip_prefix("0x").or_else(|| t.strip_prefix("0X")) {
            Some(hex) => i64::from_str_radix(hex, 16).ok(),
            None => t.parse().ok(),
        }
    }
    // or := shift ('|' shift)*;  shift := unary ('<<' unary)*;  unary := '-' unary | '(' or ')' | literal
    fn or(t: &[String], i: &mut usize) -> Option<i64> {
        let mut v = shift(t, i)?;
        while t.get(*i).map(String::as_str) == Some("|") {
            *i += 1;
            v |= shift(t, i)?;
        }
        Some(v)
    }
    fn shift(t: &[String], i: &mut usize) -> Option<i64> {
        let mut v = unary(t, i)?;
        while t.get(*i).map(String::as_str) == Some("<<") {
            *i += 1;
            let by = unary(t, i)?;
            v = v.checked_shl(u32::try_from(by).ok()?)?;
        }
        Some(v)
    }
    fn unary(t: &[String], i: &mut usize) -> Option<i64> {
        let tok = t.get(*i)?.as_str();
        *i += 1;
        match tok {
            "-" => unary(t, i).map(|v| -v),
            "(" => {
                let v = or(t, i)?;
                (t.get(*i).map(String::as_str) == Some(")")).then(|| *i += 1)?;
                Some(v)
            }
            lit => literal(lit),
        }
    }
    let mut i = 0;
    let v = or(tokens, &mut i)?;
    (i == tokens.len()).then_some(v)
}

// --------------------------------------------------------------- Rust side ---

#[derive(Default, Debug)]
struct RustApi {
    functions: BTreeMap<String, (String, Vec<String>)>,
    structs: BTreeMap<String, (bool, Vec<(String, String)>)>, // (repr(C), fields)
    opaque: BTreeSet<String>,
    type_aliases: BTreeMap<String, String>,
    consts: BTreeMap<String, (String, Vec<String>)>, // name -> (type, value tokens)
}

fn norm(ty: &str) -> String {
    // One space between tokens, none inside `*const`/`*mut`.
    tokenize(ty).join(" ").replace("* const", "*const").replace("* mut", "*mut").replace("( )", "()")
}

fn strip_rust_comments(s: &str) -> String {
    s.lines().map(|l| l.find("//").map_or(l, |i| &l[..i])).collect::<Vec<_>>().join("\n")
}

/// `name: T, name: T` -> [T]; `-> R` -> R ("()" when absent).
fn rust_fn_sig(params: &[String], after: &[String]) -> (String, Vec<String>) {
    let types = split_top(params, ",")
        .iter()
        .map(|p| {
            assert!(p.len() >= 3 && p[1] == ":", "parameter {p:?} is not `name: Type`");
            norm(&p[2..].join(" "))
        })
        .collect();
    let ret = match after.first().map(String::as_str) {
        Some("->") => norm(&after[1..].join(" ")),
        None => "()".into(),
        Some(t) => panic!("unexpected {t:?} after a parameter list"),
    };
    (ret, types)
}

fn parse_rust(text: &str) -> RustApi {
    let tokens = tokenize(&strip_rust_comments(text));
    let mut api = RustApi::default();
    let mut i = 0;
    let mut repr_c = false;
    while i < tokens.len() {
        let t = |k: usize| tokens.get(i + k).map(String::as_str).unwrap_or("");
        if t(0) == "#" && t(1) == "[" {
            let close = tokens[i..].iter().position(|x| x == "]").unwrap() + i;
            if tokens[i + 2..close].join("") == "repr(C)" {
                repr_c = true;
            }
            i = close + 1;
            continue;
        }
        if t(0) == "opaque" && t(1) == "!" && t(2) == "(" {
            let close = matching(&tokens, i + 2);
            // Doc attributes are comments here (stripped); the names are the identifiers.
            for n in &tokens[i + 3..close] {
                if n.starts_with("isocast_") {
                    api.opaque.insert(n.clone());
                }
            }
            i = close + 1;
            continue;
        }
        if t(0) == "pub" && t(1) == "struct" && t(3) == "{" {
            let name = tokens[i + 2].clone();
            let close = matching(&tokens, i + 3);
            let fields = split_top(&tokens[i + 4..close], ",")
                .iter()
                .map(|f| {
                    assert!(f.len() >= 4 && f[0] == "pub" && f[2] == ":", "field {f:?} in {name}");
                    (f[1].clone(), norm(&f[3..].join(" ")))
                })
                .collect();
            api.structs.insert(name, (repr_c, fields));
            repr_c = false;
            i = close + 1;
            continue;
        }
        if t(0) == "pub" && t(1) == "type" && t(3) == "=" {
            let end = tokens[i..].iter().position(|x| x == ";").unwrap() + i;
            api.type_aliases.insert(tokens[i + 2].clone(), norm(&tokens[i + 4..end].join(" ")));
            i = end + 1;
            continue;
        }
        if t(0) == "pub" && t(1) == "const" && t(2) != "fn" {
            let end = tokens[i..].iter().position(|x| x == ";").unwrap() + i;
            let eq = tokens[i..end].iter().position(|x| x == "=").unwrap() + i;
            api.consts.insert(tokens[i + 2].clone(), (tokens[i + 4..eq].join(" "), tokens[eq + 1..end].to_vec()));
            i = end + 1;
            continue;
        }
        if t(0) == "extern" && t(1) == "\"C\"" && t(2) == "{" {
            let close = matching(&tokens, i + 2);
            for decl in split_top(&tokens[i + 3..close], ";") {
                assert!(
                    decl.len() > 4 && decl[0] == "pub" && decl[1] == "fn" && decl[3] == "(",
                    "extern item {decl:?}"
                );
                let pclose = matching(&decl, 3);
                let sig = rust_fn_sig(&decl[4..pclose], &decl[pclose + 1..]);
                assert!(api.functions.insert(decl[2].clone(), sig).is_none(), "{} declared twice", decl[2]);
            }
            i = close + 1;
            continue;
        }
        repr_c = false; // #[repr(C)] applies to the next item only
        i += 1;
    }
    api
}

/// `Option<unsafe extern "C" fn(a: A, b: B) -> R>` -> (R, [A, B]).
fn rust_fn_pointer(alias: &str) -> (String, Vec<String>) {
    let tokens = tokenize(alias);
    let ts: Vec<&str> = tokens.iter().map(String::as_str).collect();
    assert!(
        ts.starts_with(&["Option", "<", "unsafe", "extern", "\"C\"", "fn", "("]) && ts.last() == Some(&">"),
        "callback type {alias:?} must be Option<unsafe extern \"C\" fn(..)>"
    );
    let close = matching(&tokens, 6);
    rust_fn_sig(&tokens[7..close], &tokens[close + 1..tokens.len() - 1])
}

fn rust_field_name(c: &str) -> String {
    match c {
        "type" | "fn" | "ref" | "match" | "move" | "loop" | "where" | "impl" => format!("{c}_"),
        _ => c.to_string(),
    }
}

// ------------------------------------------------------------------- tests ---

#[test]
fn header_parses() {
    let api = parse_header(&header_text());
    assert!(api.functions.len() >= 43, "only {} functions found", api.functions.len());
    assert!(api.functions.contains_key("isocast_renderer_render"));
    assert_eq!(api.opaque.len(), 3);
    assert!(api.structs.contains_key("isocast_frame_info"));
    assert!(api.enums.contains_key("isocast_param"));
    assert!(api.fn_types.contains_key("isocast_frame_fn"));
    // The translation on known cases, so that a parser bug cannot make both
    // sides agree by accident.
    let f = &api.functions["isocast_volume_create"];
    assert_eq!(f.0, "isocast_status");
    assert_eq!(f.1, vec!["*mut *mut isocast_volume", "*const isocast_volume_desc"]);
    assert_eq!(api.functions["isocast_volume_release"].0, "()");
    assert_eq!(api.functions["isocast_last_error_message"].1, Vec::<String>::new());
    assert_eq!(api.functions["isocast_status_name"].0, "*const c_char");
    let vec3 = &api.structs["isocast_vec3f"];
    assert_eq!(vec3.iter().map(|f| f.0.as_str()).collect::<Vec<_>>(), ["x", "y", "z"]);
    let fs = &api.structs["isocast_frame_stats"];
    assert!(fs.iter().any(|f| f.0 == "lists_full" && f.1 == "u64"));
    let vd = &api.structs["isocast_volume_desc"];
    assert!(vd.iter().any(|f| f.0 == "dims" && f.1 == norm("[u32; 3]")));
    assert!(vd.iter().any(|f| f.0 == "data" && f.1 == "*const c_void"));
    // Enumerator values: negative, and the stage flags written as shifts.
    let value = |e: &str, n: &str| api.enums[e].iter().find(|(k, _)| k == n).map(|&(_, v)| v);
    assert_eq!(value("isocast_status", "ISOCAST_ERR_INTERNAL"), Some(-99));
    assert_eq!(value("isocast_stage", "ISOCAST_STAGE_TRACE"), Some(1));
    assert_eq!(value("isocast_stage", "ISOCAST_STAGE_GRADIENT"), Some(1 << 12));
    assert_eq!(api.enums["isocast_stage"].len(), 13);
    let planes = &api.functions["isocast_renderer_set_clip_planes"];
    assert_eq!(planes.1, vec!["*mut isocast_renderer", "*const f32", "u32"]);
}

#[test]
fn integer_expressions() {
    let e = |s: &str| eval_int(&tokenize(s));
    assert_eq!(e("47"), Some(47));
    assert_eq!(e("-99"), Some(-99));
    assert_eq!(e("1 << 10"), Some(1024));
    assert_eq!(e("(1 << 2) | 1"), Some(5));
    assert_eq!(e("0x10u"), Some(16));
    assert_eq!(e("1 <"), None);
    assert_eq!(e("A"), None);
    assert_eq!(e("1 2"), None);
}

#[test]
fn functions_match_header() {
    let c = parse_header(&header_text());
    let rust = parse_rust(rust_text());
    let cn: BTreeSet<_> = c.functions.keys().collect();
    let rn: BTreeSet<_> = rust.functions.keys().collect();
    let missing: Vec<_> = cn.difference(&rn).collect();
    let extra: Vec<_> = rn.difference(&cn).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "ISOCAST_API functions missing from src/lib.rs: {missing:?}; declared in src/lib.rs but not in the header: {extra:?}"
    );
    let mut bad = Vec::new();
    for (name, csig) in &c.functions {
        if &rust.functions[name] != csig {
            bad.push(format!("{name}: header {csig:?}, src/lib.rs {:?}", rust.functions[name]));
        }
    }
    assert!(bad.is_empty(), "signatures differ:\n{}", bad.join("\n"));
}

#[test]
fn structs_match_header() {
    let c = parse_header(&header_text());
    let rust = parse_rust(rust_text());
    assert_eq!(c.opaque, rust.opaque, "opaque handle types");
    let mut bad = Vec::new();
    for (name, cfields) in &c.structs {
        let Some((repr_c, rfields)) = rust.structs.get(name) else {
            bad.push(format!("struct {name} is missing"));
            continue;
        };
        if !repr_c {
            bad.push(format!("struct {name} is not #[repr(C)]"));
        }
        let want: Vec<(String, String)> = cfields.iter().map(|(n, t)| (rust_field_name(n), t.clone())).collect();
        if &want != rfields {
            bad.push(format!("struct {name}:\n  header   {want:?}\n  src/lib.rs {rfields:?}"));
        }
    }
    for name in rust.structs.keys() {
        if !c.structs.contains_key(name) {
            bad.push(format!("struct {name} is not in the header"));
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn enums_match_header() {
    let c = parse_header(&header_text());
    let rust = parse_rust(rust_text());
    let mut bad = Vec::new();
    for (name, values) in &c.enums {
        match rust.type_aliases.get(name).map(String::as_str) {
            Some("c_int") => {}
            other => bad.push(format!("enum {name}: want `pub type {name} = c_int;`, have {other:?}")),
        }
        for (e, v) in values {
            match rust.consts.get(e) {
                Some((ty, rv)) if ty == name && eval_int(rv) == Some(*v) => {}
                other => bad.push(format!("{e}: header {name} = {v}, src/lib.rs {other:?}")),
            }
        }
        // No constant of this enum type that the header lacks.
        for (k, (ty, _)) in &rust.consts {
            if ty == name && !values.iter().any(|(e, _)| e == k) {
                bad.push(format!("{k} is not an enumerator of {name} in the header"));
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn callback_types_match_header() {
    let c = parse_header(&header_text());
    let rust = parse_rust(rust_text());
    for (name, csig) in &c.fn_types {
        let alias = rust.type_aliases.get(name).unwrap_or_else(|| panic!("callback type {name} is missing"));
        assert_eq!(&rust_fn_pointer(alias), csig, "callback type {name}");
    }
}

#[test]
fn version_matches_meson_project() {
    let meson = std::fs::read_to_string(repo_root().join("meson.build")).expect("meson.build");
    let at = meson.find("version:").expect("project version in meson.build");
    let v = meson[at..].split('\'').nth(1).expect("quoted version");
    let mut parts = v.split('.').map(|p| p.parse::<u32>().unwrap());
    assert_eq!(
        (parts.next().unwrap(), parts.next().unwrap()),
        (isocast_sys::ISOCAST_VERSION_MAJOR, isocast_sys::ISOCAST_VERSION_MINOR),
        "meson.build says {v}"
    );
}

/// Taking the address of every declared function makes the linker resolve each
/// one against libisocast: a declaration the library lacks fails the build of
/// this test.  The list itself is checked against the header.
#[test]
fn all_symbols_link() {
    macro_rules! addrs {
        ($($f:ident),* $(,)?) => { vec![$((stringify!($f), isocast_sys::$f as *const ())),*] };
    }
    let list = addrs!(
        isocast_status_name,
        isocast_last_error_message,
        isocast_version_number,
        isocast_version_string,
        isocast_scalar_size,
        isocast_volume_create,
        isocast_volume_retain,
        isocast_volume_release,
        isocast_volume_load_raw,
        isocast_volume_load_nrrd,
        isocast_volume_load,
        isocast_volume_generate,
        isocast_volume_get_info,
        isocast_volume_get_value,
        isocast_index_build,
        isocast_index_retain,
        isocast_index_release,
        isocast_index_get_info,
        isocast_index_intersect,
        isocast_renderer_create,
        isocast_renderer_retain,
        isocast_renderer_release,
        isocast_renderer_set_int,
        isocast_renderer_set_float,
        isocast_renderer_set_double,
        isocast_renderer_set_vec3,
        isocast_renderer_get_int,
        isocast_renderer_get_float,
        isocast_renderer_get_double,
        isocast_renderer_get_vec3,
        isocast_renderer_set_vec3d,
        isocast_renderer_get_vec3d,
        isocast_renderer_set_orbit,
        isocast_renderer_set_lights,
        isocast_renderer_set_isosurfaces,
        isocast_renderer_set_clip_planes,
        isocast_renderer_get_plan,
        isocast_param_info,
        isocast_renderer_render,
        isocast_renderer_wait,
        isocast_renderer_cancel,
        isocast_renderer_render_sync,
        isocast_channel_pixel_size,
        isocast_renderer_read_channel,
        isocast_renderer_write_png,
        isocast_renderer_write_depth_png,
        isocast_renderer_get_stats,
        isocast_renderer_get_thread_stats,
    );
    for (name, p) in &list {
        assert!(!p.is_null(), "{name}");
    }
    let names: BTreeSet<String> = list.iter().map(|(n, _)| n.to_string()).collect();
    let header: BTreeSet<String> = parse_header(&header_text()).functions.into_keys().collect();
    assert_eq!(names, header, "the list in all_symbols_link is out of date");
    // Runtime: the library answers, and its ABI is the one declared.
    let v = unsafe { isocast_sys::isocast_version_number() };
    assert_eq!(v / 10000, isocast_sys::ISOCAST_VERSION_MAJOR);
    assert!(v / 100 % 100 >= isocast_sys::ISOCAST_VERSION_MINOR);
}

/// The library this crate linked defines exactly the declared functions: a
/// shared library exports them (`nm -D`: nothing else, the version script
/// hides the rest); the `bundled` static archive defines them as globals
/// beside its internal isocast__* helpers (`nm -g`).  No nm, or a shared
/// library that cannot be located, is a failure.
#[test]
fn exported_symbols_match() {
    let (lib, args, what) = match option_env!("ISOCAST_SYS_STATIC_LIB") {
        Some(a) => (PathBuf::from(a), ["-g", "--defined-only"], "the static archive defines"),
        None => (shared_library(), ["-D", "--defined-only"], "the shared library exports"),
    };
    let out = std::process::Command::new("nm")
        .args(args)
        .arg(&lib)
        .output()
        .unwrap_or_else(|e| panic!("cannot run nm ({e}): install binutils to check {}", lib.display()));
    assert!(out.status.success(), "nm {}: {}", lib.display(), String::from_utf8_lossy(&out.stderr));
    let defined: BTreeSet<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter(|l| l.split_whitespace().count() >= 2) // not the archive's "member.o:" lines
        .filter_map(|l| l.split_whitespace().last())
        .map(|s| s.split('@').next().unwrap().to_string())
        .filter(|s| s.starts_with("isocast_") && !s.starts_with("isocast__"))
        .collect();
    assert!(!defined.is_empty(), "nm found no isocast_ symbols in {}", lib.display());
    let declared: BTreeSet<String> = parse_rust(rust_text()).functions.into_keys().collect();
    assert_eq!(defined, declared, "{what} a different set ({})", lib.display());
}

/// The shared library this test binary runs with: in the directory build.rs
/// linked from, else (an installed library found without a -L) the
/// libisocast mapped into this process.
fn shared_library() -> PathBuf {
    let name = format!("{}isocast{}", std::env::consts::DLL_PREFIX, std::env::consts::DLL_SUFFIX);
    if let Some(dir) = option_env!("ISOCAST_SYS_LIB_DIR") {
        return PathBuf::from(dir).join(name);
    }
    let _ = unsafe { isocast_sys::isocast_version_number() }; // the library is loaded
    let maps = std::fs::read_to_string("/proc/self/maps")
        .unwrap_or_else(|e| panic!("build.rs did not report the library directory and /proc/self/maps: {e}"));
    maps.lines()
        .filter_map(|l| l.split_whitespace().nth(5))
        .find(|p| PathBuf::from(p).file_name().is_some_and(|f| f.to_string_lossy().starts_with(&name)))
        .map(PathBuf::from)
        .unwrap_or_else(|| panic!("no {name} is mapped into this process: cannot locate the library to check"))
}

#[cfg(all(target_pointer_width = "64", not(windows)))]
#[test]
fn lp64_layout() {
    use core::mem::{align_of, offset_of, size_of};
    use isocast_sys::*;
    // Printed once by a C program (sizeof, _Alignof, offsetof) compiled against
    // isocast.h on x86_64 Linux; tests/test_abi_layout.c pins the same values.
    macro_rules! layout {
        ($t:ident, $size:expr, $align:expr, { $($f:ident : $off:expr),* $(,)? }) => {{
            assert_eq!(size_of::<$t>(), $size, "sizeof({})", stringify!($t));
            assert_eq!(align_of::<$t>(), $align, "_Alignof({})", stringify!($t));
            $(assert_eq!(offset_of!($t, $f), $off, "offsetof({}, {})", stringify!($t), stringify!($f));)*
            (stringify!($t), vec![$(stringify!($f)),*])
        }};
    }
    let checked = vec![
        layout!(isocast_vec3f, 12, 4, { x: 0, y: 4, z: 8 }),
        layout!(isocast_volume_desc, 112, 8, { size: 0, dims: 8, type_: 20, spacing: 24, origin: 36,
            data: 48, data_size: 56, release_fn: 64, release_user_data: 72, reserved: 80 }),
        layout!(isocast_raw_desc, 104, 8, { size: 0, path: 8, dims: 16, type_: 28, endian: 32,
            header_offset: 40, spacing: 48, origin: 60, reserved: 72 }),
        layout!(isocast_generator_desc, 104, 8, { size: 0, generator: 8, dims: 12, type_: 24, seed: 32,
            params: 40, num_threads: 72, reserved32: 76, reserved: 80 }),
        layout!(isocast_volume_info, 96, 8, { size: 0, dims: 8, type_: 20, spacing: 24, origin: 36,
            value_min: 48, value_max: 56, suggested_isovalue: 64, sample_bytes: 72, borrowed: 80,
            nonfinite_count: 84, flags: 88, format: 92 }),
        layout!(isocast_load_desc, 48, 8, { size: 0, format: 8, flags: 12, reserved: 16 }),
        layout!(isocast_index_desc, 48, 8, { size: 0, block_size: 8, num_threads: 12, reserved: 16 }),
        layout!(isocast_index_info, 72, 8, { size: 0, block_size: 8, blocks: 12, num_blocks: 24,
            num_bono_nodes: 32, bono_depth: 40, reserved32: 44, index_bytes: 48, sample_bytes: 56,
            build_ms: 64 }),
        layout!(isocast_light, 32, 4, { type_: 0, vector: 4, color: 16, cast_shadows: 28 }),
        layout!(isocast_isosurface, 24, 8, { value: 0, color: 8, opacity: 20 }),
        layout!(isocast_frame_plan, 40, 8, { size: 0, stages: 8, num_isosurfaces: 12, num_lights: 16,
            num_shadow_lights: 20, ao_samples: 24, num_clip_planes: 28, max_layers: 32,
            secondary_rays_per_hit: 36 }),
        layout!(isocast_frame_stats, 192, 8, { size: 0, frame_id: 8, width: 16, height: 20,
            num_threads: 24, render_mode: 28, rays_cast: 32, traversal_steps: 40, cells_tested: 48,
            hits: 56, misses: 64, bono_nodes_visited: 72, blocks_projected: 80, lists_empty: 88,
            lists_partial: 96, lists_full: 104, miss_after_partial: 112, miss_after_full: 120,
            resumed: 128, time_phase1_ms: 136, time_schedule_ms: 144, time_phase2_ms: 152,
            time_total_ms: 160, evaluations: 168, hybrid_k: 176, reserved32: 180, nodes_listed: 184 }),
        layout!(isocast_thread_stats, 72, 8, { size: 0, rays_cast: 8, traversal_steps: 16,
            cells_tested: 24, hits: 32, blocks_projected: 40, tasks: 48, time_phase1_ms: 56,
            time_phase2_ms: 64 }),
        layout!(isocast_query_desc, 64, 8, { size: 0, isovalue: 8, accuracy: 16, precision: 20,
            normal_method: 24, flags: 28, reserved: 32 }),
        layout!(isocast_ray, 64, 8, { org: 0, dir: 24, tnear: 48, tfar: 56 }),
        layout!(isocast_ray_hit, 40, 8, { t: 0, error: 8, cell: 16, normal: 24, reserved32: 36 }),
        layout!(isocast_frame_info, 72, 8, { size: 0, frame_id: 8, event: 16, status: 20, progress: 24,
            tiles_done: 28, tiles_total: 32, width: 36, height: 40, rgba8: 48, depth: 56, stats: 64 }),
    ];
    assert_eq!(size_of::<isocast_status>(), 4, "C enums are int-sized");
    assert_eq!(size_of::<isocast_frame_fn>(), 8, "a nullable function pointer");
    assert_eq!(size_of::<isocast_release_fn>(), 8, "a nullable function pointer");
    // Every struct of the header and every field is in the table above, so a
    // field added to the header needs its offset here too.
    let c = parse_header(&header_text());
    let table: BTreeMap<&str, Vec<&str>> = checked.into_iter().collect();
    for (name, fields) in &c.structs {
        let want: Vec<String> = fields.iter().map(|(n, _)| rust_field_name(n)).collect();
        assert_eq!(
            table.get(name.as_str()).map(|v| v.iter().map(|s| s.to_string()).collect::<Vec<_>>()),
            Some(want),
            "the LP64 table lacks (fields of) {name}"
        );
    }
    assert_eq!(table.len(), c.structs.len(), "the LP64 table has a struct the header lacks");
}
