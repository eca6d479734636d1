//! The checks of every shared library before it goes into an FMU, on each
//! platform in its own format:
//!
//! * it exports exactly the C functions of its standard, every one and
//!   nothing else: the dynamic symbols of an ELF shared object (`nm -D`), the
//!   export table of a PE DLL (`objdump -p`);
//! * it needs nothing beyond the platform's C runtime and system libraries:
//!   the `NEEDED` entries of an ELF object (glibc's libraries and the GCC
//!   unwinder), the imported DLLs of a PE (system DLLs of every Windows 10
//!   and later; the MinGW runtime, libgcc and winpthread, is linked in);
//! * the newest glibc symbol version an ELF object requires, reported: the
//!   oldest glibc it loads on.
//!
//! The list of functions comes from the FMI runtime, through
//! [`exported_functions`] alone.

use std::collections::BTreeSet;
use std::path::Path;

use crate::platform::{Fmi, Os, Platform};
use crate::util::{Result, output, rel};

/// The C functions an FMU of `fmi` exports: the names of the FMI runtime's
/// declarative table of C functions, the one its fronts are generated
/// from. The only place the xtask reads it.
pub fn exported_functions(fmi: Fmi) -> &'static [&'static str] {
    match fmi {
        Fmi::Fmi2 => fmi_runtime::fmi2::FUNCTIONS,
        Fmi::Fmi3 => fmi_runtime::fmi3::FUNCTIONS,
    }
}

/// The shared libraries an ELF FMU binary may need: glibc's and the GCC unwinder.
const ALLOWED_NEEDED: [&str; 7] = [
    "libc.so",
    "libm.so",
    "libdl.so",
    "libpthread.so",
    "librt.so",
    "libgcc_s.so",
    "ld-linux",
];

/// The DLLs a Windows FMU binary may import: the system's own, on every
/// Windows 10 and later (Rust's std needs that version), lower case.
const ALLOWED_DLLS: [&str; 9] = [
    "kernel32.dll",
    "ntdll.dll",
    "msvcrt.dll",
    "bcryptprimitives.dll",
    "bcrypt.dll",
    "advapi32.dll",
    "userenv.dll",
    "ws2_32.dll",
    "api-ms-win-core-", // API sets, resolved by the loader to system DLLs
];

/// What the checks found, for the build's summary.
pub struct Checked {
    /// The newest glibc symbol version it requires (ELF), with the symbols
    /// that require it.
    pub glibc: Option<(String, Vec<String>)>,
}

/// Checks `library`, built for `platform` as an FMU of `fmi` (see the module docs).
pub fn check(platform: &Platform, fmi: Fmi, library: &Path) -> Result<Checked> {
    let (exported, needs, glibc) = match platform.os {
        Os::Linux => {
            let (exported, needs) = elf_exports_and_needs(platform, library)?;
            (exported, needs, Some(elf_glibc(platform, library)?))
        }
        Os::Windows => {
            let (exported, needs) = pe_exports_and_imports(platform, library)?;
            (exported, needs, None)
        }
    };
    let name = rel(library);
    let functions: BTreeSet<&str> = exported_functions(fmi).iter().copied().collect();
    let missing: Vec<&str> = functions
        .iter()
        .copied()
        .filter(|f| !exported.contains(*f))
        .collect();
    if !missing.is_empty() {
        return Err(format!("{name} does not export {}", missing.join(", ")));
    }
    let extra: Vec<&str> = exported
        .iter()
        .map(String::as_str)
        .filter(|s| !functions.contains(s))
        .collect();
    if !extra.is_empty() {
        return Err(format!(
            "{name} exports more than the {} functions of FMI {}: {}",
            functions.len(),
            fmi.version(),
            extra.join(", ")
        ));
    }
    let foreign: Vec<&str> = needs
        .iter()
        .map(String::as_str)
        .filter(|n| !allowed(platform.os, n))
        .collect();
    if !foreign.is_empty() {
        return Err(format!(
            "{name} needs libraries outside the {} C runtime and system libraries: {}",
            platform.name,
            foreign.join(", ")
        ));
    }
    let glibc_text = glibc
        .as_ref()
        .map(|(v, syms)| format!("; glibc {v} or newer ({})", syms.join(", ")))
        .unwrap_or_default();
    println!(
        "checked {name}: exactly the {} FMI {} functions; needs {}{glibc_text}",
        functions.len(),
        fmi.version(),
        needs.join(" ")
    );
    Ok(Checked { glibc })
}

fn allowed(os: Os, needed: &str) -> bool {
    match os {
        Os::Linux => ALLOWED_NEEDED.iter().any(|a| needed.starts_with(a)),
        Os::Windows => {
            let lower = needed.to_ascii_lowercase();
            ALLOWED_DLLS
                .iter()
                .any(|a| lower == *a || (a.ends_with('-') && lower.starts_with(a)))
        }
    }
}

/// The defined dynamic symbols (all of them functions, else an error) and
/// the `NEEDED` libraries of an ELF shared object.
fn elf_exports_and_needs(
    platform: &Platform,
    library: &Path,
) -> Result<(BTreeSet<String>, Vec<String>)> {
    let symbols = output(
        platform
            .tool("nm")
            .args(["-D", "--defined-only"])
            .arg(library),
    )?;
    let mut exported = BTreeSet::new();
    for line in symbols.lines() {
        let mut f = line.split_whitespace().rev();
        let (Some(name), Some(kind)) = (f.next(), f.next()) else {
            continue;
        };
        if kind != "T" {
            return Err(format!(
                "{} exports `{name}`, which is not a function (nm kind {kind})",
                rel(library)
            ));
        }
        exported.insert(name.to_string());
    }
    let dynamic = output(platform.tool("readelf").args(["-d", "-W"]).arg(library))?;
    let needs = dynamic
        .lines()
        .filter(|l| l.contains("(NEEDED)"))
        .filter_map(|l| Some(l.split('[').nth(1)?.split(']').next()?.to_string()))
        .collect();
    Ok((exported, needs))
}

/// The newest `GLIBC_x.y[.z]` version an ELF object requires, with the
/// symbols bound to it.
fn elf_glibc(platform: &Platform, library: &Path) -> Result<(String, Vec<String>)> {
    let symbols = output(
        platform
            .tool("readelf")
            .args(["--dyn-syms", "-W"])
            .arg(library),
    )?;
    let mut newest: Option<(Vec<u32>, String)> = None;
    let mut by_version: Vec<(String, String)> = Vec::new();
    for line in symbols.lines() {
        // `  6: 0000000000000000  0 FUNC  GLOBAL DEFAULT  UND memcpy@GLIBC_2.14 (4)`
        let Some((name, version)) = line
            .split_whitespace()
            .find_map(|field| field.split_once("@GLIBC_"))
        else {
            continue;
        };
        let key: Vec<u32> = version.split('.').filter_map(|n| n.parse().ok()).collect();
        by_version.push((version.to_string(), name.to_string()));
        if newest.as_ref().is_none_or(|(k, _)| key > *k) {
            newest = Some((key, version.to_string()));
        }
    }
    let Some((_, version)) = newest else {
        return Err(format!("{} binds no glibc symbol", rel(library)));
    };
    let mut names: Vec<String> = by_version
        .into_iter()
        .filter(|(v, _)| *v == version)
        .map(|(_, n)| n)
        .collect();
    names.sort();
    names.dedup();
    Ok((version, names))
}

/// The export table's names and the imported DLLs of a PE DLL (`objdump -p`).
fn pe_exports_and_imports(
    platform: &Platform,
    library: &Path,
) -> Result<(BTreeSet<String>, Vec<String>)> {
    let dump = output(platform.tool("objdump").arg("-p").arg(library))?;
    let imports = dump
        .lines()
        .filter_map(|l| l.trim().strip_prefix("DLL Name: "))
        .map(str::to_string)
        .collect();
    let exports = dump
        .lines()
        .skip_while(|l| !l.contains("[Ordinal/Name Pointer] Table"))
        .skip(1)
        .take_while(|l| l.trim_start().starts_with('['))
        .filter_map(|l| l.split(']').nth(1))
        .map(|name| name.trim().to_string())
        .collect();
    Ok((exports, imports))
}
