//! The FMU loads and steps on an old distribution: a Debian 11 "bullseye" root (glibc 2.31,
//! as Ubuntu 20.04; RHEL 8 has 2.28, the FMU binary needs at most 2.17) made with
//! `debootstrap --variant=minbase bullseye` and entered with `chroot`. Inside it,
//! `tests/old_glibc/loader.c` (built for glibc 2.17 with zig) dlopens the FMU's binary, checks
//! `fmi2GetVersion`, instantiates with the FMU's GUID and resources, initializes, runs 200
//! doSteps of 5 ms and reads `com.x`; the value must equal what the same binary computes in
//! this process. A negative control runs the host-linked cdylib in the same root: it must
//! fail with glibc's "version `GLIBC_2.xx' not found" whenever it needs a glibc above 2.31.
//!
//! Needs root (chroot, debootstrap), the Debian package `debootstrap` and, the first time,
//! the Debian archive (~215 MB; about 33 s on an idle machine). The root is cached in
//! `<target>/old-glibc/bullseye` (a marker file says debootstrap finished), so later runs
//! reuse it. Nothing here skips: without root, debootstrap or the archive the test fails
//! and says why.

mod elf_info;
mod fmu_support;
#[allow(dead_code)]
#[path = "../fmu-build/src/zig.rs"]
mod zig;

use std::fs::File;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

const SUITE: &str = "bullseye";
/// glibc of the suite (`chroot ROOT /lib/x86_64-linux-gnu/libc.so.6` prints it).
const SUITE_GLIBC: [u32; 2] = [2, 31];
const MARKER: &str = ".multicontact-com-debootstrap-complete";
const STEPS: u32 = 200;
const STEP: f64 = 0.005;

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// `<target>/<profile>` of this test run (the test executable is in its `deps/`).
fn profile_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.parent()
        .and_then(Path::parent)
        .expect("test executable in <target>/<profile>/deps")
        .to_path_buf()
}

fn show(out: &Output) -> String {
    let tail = |b: &[u8]| {
        let s = String::from_utf8_lossy(b);
        let lines: Vec<&str> = s.lines().collect();
        lines[lines.len().saturating_sub(15)..].join("\n")
    };
    format!(
        "{}\n--- stdout (end) ---\n{}\n--- stderr (end) ---\n{}",
        out.status,
        tail(&out.stdout),
        tail(&out.stderr)
    )
}

fn find_program(name: &str) -> Option<PathBuf> {
    let path = std::env::var_os("PATH").unwrap_or_default();
    std::env::split_paths(&path)
        .chain(["/usr/sbin", "/sbin"].map(PathBuf::from))
        .map(|d| d.join(name))
        .find(|p| p.is_file())
}

fn effective_uid() -> u32 {
    // /proc/self belongs to the process's effective user.
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata("/proc/self").expect("stat /proc/self").uid()
}

/// Mount points at or below `dir` (debootstrap mounts /proc and /sys in the root while it runs;
/// an interrupted run can leave them mounted).
fn mounts_below(dir: &Path) -> Vec<String> {
    let mounts = std::fs::read_to_string("/proc/self/mounts").unwrap_or_default();
    let dir = dir.to_string_lossy().into_owned();
    mounts
        .lines()
        .filter_map(|l| l.split_whitespace().nth(1))
        .filter(|m| *m == dir || m.starts_with(&format!("{dir}/")))
        .map(String::from)
        .collect()
}

/// The bullseye root, made once per target directory and reused.
fn old_root() -> &'static Path {
    static ROOT: OnceLock<PathBuf> = OnceLock::new();
    ROOT.get_or_init(|| {
        let base = profile_dir()
            .parent()
            .expect("<target>/<profile>")
            .join("old-glibc");
        std::fs::create_dir_all(&base).expect("create <target>/old-glibc");
        let root = base.join(SUITE);
        // One debootstrap at a time per target directory (test processes of parallel runs).
        let lock = File::create(base.join("lock")).expect("create the lock file");
        lock.lock().expect("lock <target>/old-glibc/lock");
        let libc = root.join("lib/x86_64-linux-gnu/libc.so.6");
        if root.join(MARKER).is_file() && libc.is_file() {
            return root;
        }
        assert_eq!(
            effective_uid(),
            0,
            "making the {SUITE} root needs root (debootstrap, chroot); this test cannot run here"
        );
        let debootstrap = find_program("debootstrap").unwrap_or_else(|| {
            panic!("debootstrap not found: install the Debian package (apt-get install debootstrap; .ci/test does)")
        });
        let part = base.join(format!("{SUITE}.part"));
        for d in [&root, &part] {
            let mounted = mounts_below(d);
            assert!(
                mounted.is_empty(),
                "{mounted:?} still mounted below {} (an interrupted debootstrap?): umount them first",
                d.display()
            );
            if d.exists() {
                std::fs::remove_dir_all(d).unwrap_or_else(|e| panic!("remove {}: {e}", d.display()));
            }
        }
        eprintln!("fmu_old_glibc: debootstrap --variant=minbase {SUITE} {} (once; ~215 MB)", part.display());
        let t = std::time::Instant::now();
        let out = Command::new(&debootstrap)
            .args(["--variant=minbase", SUITE])
            .arg(&part)
            .stdin(Stdio::null())
            .output()
            .unwrap_or_else(|e| panic!("run {}: {e}", debootstrap.display()));
        assert!(
            out.status.success(),
            "debootstrap --variant=minbase {SUITE} failed (it needs root and the Debian archive): {}",
            show(&out)
        );
        eprintln!("fmu_old_glibc: debootstrap took {:.1} s", t.elapsed().as_secs_f64());
        std::fs::rename(&part, &root).expect("move the finished root in place");
        std::fs::write(
            root.join(MARKER),
            format!("debootstrap --variant=minbase {SUITE}: complete\n"),
        )
        .expect("write the marker");
        root
    })
}

/// A scratch directory inside the root (`/tmp/multicontact-com-<pid>-<name>` there), removed
/// when dropped.
struct Scratch {
    host: PathBuf,
    inside: String,
}

impl Scratch {
    fn new(root: &Path, name: &str) -> Scratch {
        let inside = format!("/tmp/multicontact-com-{}-{name}", std::process::id());
        let host = root.join(inside.trim_start_matches('/'));
        let _ = std::fs::remove_dir_all(&host);
        std::fs::create_dir_all(&host).expect("scratch directory in the root");
        Scratch { host, inside }
    }
}

impl Drop for Scratch {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.host);
    }
}

/// `chroot ROOT ARGS...` with a clean environment (nothing of the host's LD_* leaks in).
fn chroot(root: &Path, args: &[&str]) -> Output {
    Command::new(find_program("chroot").expect("chroot (coreutils)"))
        .arg(root)
        .args(args)
        .env_clear()
        .env("PATH", "/usr/sbin:/usr/bin:/sbin:/bin")
        .env("LC_ALL", "C")
        .stdin(Stdio::null())
        .output()
        .expect("run chroot")
}

/// Build tests/old_glibc/loader.c for glibc 2.17 into the scratch directory.
fn build_loader(scratch: &Scratch) -> String {
    let zig = zig::Zig::find(&workspace()).unwrap_or_else(|e| panic!("{e}"));
    let src = workspace().join("tests/old_glibc/loader.c");
    let exe = scratch.host.join("loader");
    let out = zig
        .cc()
        .args(["-O2", "-Wall", "-Werror"])
        .arg(&src)
        .arg("-o")
        .arg(&exe)
        .arg("-ldl")
        .stdin(Stdio::null())
        .output()
        .expect("run zig cc");
    assert!(out.status.success(), "zig cc loader.c: {}", show(&out));
    let too_new: Vec<_> = elf_info::read(&exe)
        .glibc_versions()
        .into_iter()
        .filter(|(n, _)| n.as_slice() > [2, 17].as_slice())
        .collect();
    assert!(too_new.is_empty(), "the loader needs {too_new:?}");
    format!("{}/loader", scratch.inside)
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap_or_else(|e| panic!("create {}: {e}", to.display()));
    for e in std::fs::read_dir(from).unwrap_or_else(|e| panic!("read {}: {e}", from.display())) {
        let p = e.expect("dir entry").path();
        let dest = to.join(p.file_name().expect("file name"));
        if p.is_dir() {
            copy_dir(&p, &dest);
        } else {
            std::fs::copy(&p, &dest).unwrap_or_else(|e| panic!("copy {}: {e}", p.display()));
        }
    }
}

#[test]
fn root_has_the_old_glibc() {
    let out = chroot(old_root(), &["/lib/x86_64-linux-gnu/libc.so.6"]);
    assert!(out.status.success(), "run the root's libc.so.6: {}", show(&out));
    let banner = String::from_utf8_lossy(&out.stdout);
    let want = format!("release version {}.{}.", SUITE_GLIBC[0], SUITE_GLIBC[1]);
    assert!(
        banner.contains(&want),
        "the {SUITE} root's glibc is not {SUITE_GLIBC:?}: {banner}"
    );
}

#[test]
fn fmu_loads_and_steps_in_the_old_root() {
    let root = old_root();
    let scratch = Scratch::new(root, "fmu");
    let loader = build_loader(&scratch);
    let fmu = fmu_support::Fmu::get();
    let fmu_dir = scratch.host.join("fmu");
    copy_dir(&fmu.dir, &fmu_dir);
    let guid = fmu.md.guid.clone();
    let so = format!("{}/fmu/binaries/linux64/MultiContactCoM.so", scratch.inside);
    let resources = format!("file://{}/fmu/resources", scratch.inside);
    let vr = fmu_support::vr("com.x").to_string();
    let out = chroot(root, &[&loader, &so, &guid, &resources, &vr, &STEPS.to_string()]);
    assert!(
        out.status.success(),
        "the FMU in the {SUITE} root: {}",
        show(&out)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let value: f64 = stdout
        .split_whitespace()
        .find_map(|w| w.strip_prefix("value="))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no value in the loader's output `{stdout}`"));
    assert!(stdout.contains("version=2.0"), "{stdout}");
    assert!(stdout.contains(&format!("steps={STEPS}")), "{stdout}");
    assert!(value.is_finite(), "com.x = {value}");

    // The same binary, the same calls, in this process (host glibc).
    let mut s = fmu_support::Slave::new(fmu, "host", false);
    s.init(0.0);
    for k in 0..STEPS {
        assert_eq!(
            s.do_step_at(f64::from(k) * STEP, STEP),
            fmu_support::OK,
            "{:?}",
            s.logs()
        );
    }
    let host = s.real("com.x");
    // Only libm can differ between the two glibcs (last-bit differences of exp/log/pow).
    assert!(
        (value - host).abs() <= 1e-9,
        "com.x after {STEPS} steps: {value} in the {SUITE} root, {host} on the host"
    );
    eprintln!("com.x after {STEPS} steps: {value} ({SUITE} root), {host} (host)");
}

/// The control: the host-linked cdylib needs the build machine's glibc, so in the root it
/// fails to load exactly when it needs a version above the root's.
#[test]
fn host_linked_cdylib_fails_in_the_old_root_when_it_needs_a_newer_glibc() {
    let root = old_root();
    let scratch = Scratch::new(root, "native");
    let loader = build_loader(&scratch);
    let native = fmu_support::native_cdylib();
    let needs_newer: Vec<String> = elf_info::read(&native)
        .glibc_versions()
        .into_iter()
        .filter(|(n, _)| n.as_slice() > SUITE_GLIBC.as_slice())
        .map(|(_, v)| v)
        .collect();
    std::fs::copy(&native, scratch.host.join("native.so")).expect("copy the cdylib into the root");
    let so = format!("{}/native.so", scratch.inside);
    let vr = fmu_support::vr("com.x").to_string();
    let out = chroot(root, &[&loader, &so, "-", "file:///", &vr, "1"]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    if needs_newer.is_empty() {
        // Built on a machine with glibc <= 2.31: it loads; the GUID "-" is then refused.
        assert!(
            stderr.contains("fmi2Instantiate returned NULL"),
            "the cdylib needs no glibc above {SUITE_GLIBC:?} but did not load: {}",
            show(&out)
        );
    } else {
        assert!(
            !out.status.success(),
            "the cdylib needing {needs_newer:?} loaded in the {SUITE} root"
        );
        let missing = stderr
            .split("version `")
            .nth(1)
            .and_then(|r| r.split('\'').next())
            .unwrap_or_else(|| panic!("no \"version `...' not found\" in: {}", show(&out)));
        assert!(
            stderr.contains("not found") && needs_newer.iter().any(|v| v == missing),
            "dlopen failed for another reason than {needs_newer:?}: {}",
            show(&out)
        );
        eprintln!("host-linked cdylib in the {SUITE} root: {}", stderr.trim());
    }
}
