//! Golden files: a result is compared with the committed file and a difference fails with
//! a readable diff. With the bless variable set (natively only) the file is written
//! instead and the test says so loudly; `scripts/test.sh` unsets both bless variables and
//! ends with `git diff --exit-code` over every golden, so a stray bless cannot pass CI.

#[cfg(not(target_arch = "wasm32"))]
use std::io::Write;

/// Rewrites the science goldens (digests, schemas, episode packs).
pub const BLESS_VAR: &str = "GLIDER_BLESS";
/// Rewrites the Mission View's golden images.
pub const VIEW_BLESS_VAR: &str = "GLIDER_VIEW_BLESS";

/// Differing lines shown before the diff is cut.
const MAX_SHOWN: usize = 12;
/// Characters of a long line shown around its first difference.
const WINDOW: usize = 120;

/// Checks `actual` against the golden at `path` (absolute, e.g.
/// `concat!(env!("CARGO_MANIFEST_DIR"), "/tests/golden/x.txt")`) whose text, compiled in
/// with `include_str!`, is `committed`, so the check also runs in wasm. Blessed by
/// `GLIDER_BLESS`.
pub fn check(path: &str, committed: &str, actual: &str) {
    check_with(BLESS_VAR, path, committed, actual);
}

/// [`check`] with another bless variable.
pub fn check_with(var: &str, path: &str, committed: &str, actual: &str) {
    if bless(var, path, actual.as_bytes()) {
        return;
    }
    if committed != actual {
        panic!("{}", report(var, path, committed, actual));
    }
}

/// [`check`] for a golden read now from disk (native tests only); a missing file counts as
/// empty.
#[cfg(not(target_arch = "wasm32"))]
pub fn check_file(path: impl AsRef<std::path::Path>, actual: &str) {
    let path = path.as_ref();
    let committed = std::fs::read_to_string(path).unwrap_or_default();
    check(&path.to_string_lossy(), &committed, actual);
}

/// Natively, when `var` is set: writes `bytes` to `path`, prints
/// `blessed <path>: commit it with a reason`, and returns true. Otherwise (and always in
/// wasm) returns false. For goldens compared with a tolerance, such as images.
pub fn bless(var: &str, path: &str, bytes: &[u8]) -> bool {
    #[cfg(not(target_arch = "wasm32"))]
    if std::env::var_os(var).is_some_and(|v| !v.is_empty()) {
        std::fs::write(path, bytes).unwrap_or_else(|e| panic!("bless {path}: {e}"));
        let _ = writeln!(
            std::io::stderr(),
            "\n==> blessed {}: commit it with a reason ({var} is set)\n",
            shown(path)
        );
        return true;
    }
    let _ = (var, path, bytes);
    false
}

/// The path relative to the repository root where it is inside it.
fn shown(path: &str) -> String {
    let root = crate::repo_root();
    let p = std::path::Path::new(path);
    let p = p.canonicalize().unwrap_or_else(|_| p.to_path_buf());
    p.strip_prefix(&root).unwrap_or(&p).display().to_string()
}

/// The failure message: which golden, a line diff (`-` committed, `+` now), and how to bless.
fn report(var: &str, path: &str, committed: &str, actual: &str) -> String {
    let mut out = format!("golden {} differs from this run (- committed, + now):\n", shown(path));
    let (old, new): (Vec<&str>, Vec<&str>) = (committed.lines().collect(), actual.lines().collect());
    let changes = diff(&old, &new);
    for (k, (a, b)) in changes.iter().enumerate() {
        if k == MAX_SHOWN {
            out.push_str(&format!("  … {} more changed lines\n", changes.len() - k));
            break;
        }
        let (a_cut, b_cut) = cut_pair(a.map_or("", |(_, l)| l), b.map_or("", |(_, l)| l));
        if let Some((i, _)) = a {
            out.push_str(&format!("  line {:>4} - {a_cut}\n", i + 1));
        }
        if let Some((j, _)) = b {
            out.push_str(&format!("  line {:>4} + {b_cut}\n", j + 1));
        }
    }
    if changes.is_empty() {
        out.push_str("  (the lines agree; the line endings or the final newline differ)\n");
    }
    out.push_str(&format!(
        "after an intentional change, rerun natively with {var}=1 and commit the file with the reason"
    ));
    out
}

/// A line and its index.
type Line<'a> = (usize, &'a str);
type Side<'a> = Option<Line<'a>>;

/// Changed lines of `old` → `new` as (removed, added) pairs, by longest common subsequence
/// for goldens of up to a few thousand lines and line by line beyond.
fn diff<'a>(old: &[&'a str], new: &[&'a str]) -> Vec<(Side<'a>, Side<'a>)> {
    let (n, m) = (old.len(), new.len());
    if n.saturating_mul(m) > 16_000_000 {
        return (0..n.max(m))
            .filter(|&k| old.get(k) != new.get(k))
            .map(|k| (old.get(k).map(|l| (k, *l)), new.get(k).map(|l| (k, *l))))
            .collect();
    }
    // lcs[i][j]: common subsequence length of old[i..] and new[j..].
    let mut lcs = vec![0u32; (n + 1) * (m + 1)];
    let at = |i: usize, j: usize| i * (m + 1) + j;
    for i in (0..n).rev() {
        for j in (0..m).rev() {
            lcs[at(i, j)] = if old[i] == new[j] {
                lcs[at(i + 1, j + 1)] + 1
            } else {
                lcs[at(i + 1, j)].max(lcs[at(i, j + 1)])
            };
        }
    }
    let (mut i, mut j, mut out) = (0, 0, Vec::new());
    let (mut removed, mut added): (Vec<Line<'a>>, Vec<Line<'a>>) = (Vec::new(), Vec::new());
    let flush = |removed: &mut Vec<Line<'a>>, added: &mut Vec<Line<'a>>, out: &mut Vec<_>| {
        let k = removed.len().max(added.len());
        for x in 0..k {
            out.push((removed.get(x).copied(), added.get(x).copied()));
        }
        removed.clear();
        added.clear();
    };
    while i < n || j < m {
        if i < n && j < m && old[i] == new[j] {
            flush(&mut removed, &mut added, &mut out);
            i += 1;
            j += 1;
        } else if j == m || (i < n && lcs[at(i + 1, j)] >= lcs[at(i, j + 1)]) {
            removed.push((i, old[i]));
            i += 1;
        } else {
            added.push((j, new[j]));
            j += 1;
        }
    }
    flush(&mut removed, &mut added, &mut out);
    out
}

/// Both lines cut to a window around their first difference, so a one-line megabyte JSON
/// file still shows where it changed.
fn cut_pair(a: &str, b: &str) -> (String, String) {
    let first = a.chars().zip(b.chars()).take_while(|(x, y)| x == y).count();
    (cut(a, first), cut(b, first))
}

fn cut(line: &str, at: usize) -> String {
    let len = line.chars().count();
    if len <= 2 * WINDOW {
        return line.to_owned();
    }
    let start = at.saturating_sub(WINDOW / 2).min(len.saturating_sub(WINDOW));
    let body: String = line.chars().skip(start).take(WINDOW).collect();
    let head = if start > 0 {
        format!("[char {start}] …")
    } else {
        String::new()
    };
    let tail = if start + WINDOW < len { "…" } else { "" };
    format!("{head}{body}{tail}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_changed_line_is_shown_removed_and_added() {
        let r = report("GLIDER_BLESS", "/x/golden.txt", "a\nb\nc\n", "a\nB\nc\n");
        assert!(r.contains("line    2 - b\n") && r.contains("line    2 + B\n"), "{r}");
        assert!(!r.contains("- a") && r.contains("GLIDER_BLESS=1"), "{r}");
    }

    #[test]
    fn an_inserted_line_does_not_shift_the_rest() {
        let d = diff(&["a", "b", "c"], &["a", "x", "b", "c"]);
        assert_eq!(d, vec![(None, Some((1, "x")))]);
    }

    #[test]
    fn a_long_line_is_cut_around_its_first_difference() {
        let a = "0".repeat(10_000) + "old" + &"1".repeat(10_000);
        let b = "0".repeat(10_000) + "new" + &"1".repeat(10_000);
        let (ca, cb) = cut_pair(&a, &b);
        assert!(ca.contains("old") && cb.contains("new") && ca.len() < 200, "{ca}");
        assert!(ca.starts_with("[char 9940]"), "{ca}");
    }

    #[test]
    fn an_equal_golden_passes_and_a_different_one_fails() {
        check_with("GLIDER_TESTDATA_NEVER_SET", "/nonexistent/g.txt", "same\n", "same\n");
        let caught = std::panic::catch_unwind(|| {
            check_with("GLIDER_TESTDATA_NEVER_SET", "/nonexistent/g.txt", "one\n", "two\n")
        });
        assert!(caught.is_err());
    }
}
