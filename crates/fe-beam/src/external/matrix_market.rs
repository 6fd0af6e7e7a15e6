//! Matrix Market files: the reader of a matrix bridge's M, K and C (coordinate or array, real
//! or integer, general or symmetric), its checks, and the writer of `pbi export`.

use super::file_error;
use crate::error::BeamError;
use faer::{Mat, Side};
use std::path::Path;

/// A dense matrix read from a Matrix Market file (`coordinate` or `array`, `real` or `integer`,
/// `general` or `symmetric`).
pub fn read_matrix_market(path: &Path) -> Result<Mat<f64>, BeamError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| file_error(path, None, format!("cannot read: {e}")))?;
    let mut lines = text.lines().enumerate().map(|(i, l)| (i + 1, l.trim()));
    let (_, banner) = lines
        .next()
        .ok_or_else(|| file_error(path, Some(1), "empty file"))?;
    let words: Vec<String> = banner.split_whitespace().map(str::to_lowercase).collect();
    if words.len() != 5 || words[0] != "%%matrixmarket" || words[1] != "matrix" {
        return Err(file_error(
            path,
            Some(1),
            "not a Matrix Market file: the first line must be `%%MatrixMarket matrix \
             coordinate|array real|integer general|symmetric`",
        ));
    }
    let coordinate = match words[2].as_str() {
        "coordinate" => true,
        "array" => false,
        other => {
            return Err(file_error(
                path,
                Some(1),
                format!("format `{other}`: use coordinate or array"),
            ));
        }
    };
    if !matches!(words[3].as_str(), "real" | "integer" | "double") {
        return Err(file_error(
            path,
            Some(1),
            format!("field `{}`: only real matrices are read", words[3]),
        ));
    }
    let symmetric = match words[4].as_str() {
        "general" => false,
        "symmetric" => true,
        other => {
            return Err(file_error(
                path,
                Some(1),
                format!("symmetry `{other}`: use general or symmetric"),
            ));
        }
    };
    let mut data = lines.filter(|(_, l)| !l.is_empty() && !l.starts_with('%'));
    let (size_line, size) = data
        .next()
        .ok_or_else(|| file_error(path, None, "no size line"))?;
    let parse_usize = |line: usize, w: &str| {
        w.parse::<usize>()
            .map_err(|_| file_error(path, Some(line), format!("`{w}` is not a whole number")))
    };
    let parse_f64 = |line: usize, w: &str| {
        w.parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(|| file_error(path, Some(line), format!("`{w}` is not a finite number")))
    };
    let sizes: Vec<&str> = size.split_whitespace().collect();
    let expected = if coordinate { 3 } else { 2 };
    if sizes.len() != expected {
        return Err(file_error(
            path,
            Some(size_line),
            format!("the size line needs {expected} numbers"),
        ));
    }
    let (rows, cols) = (
        parse_usize(size_line, sizes[0])?,
        parse_usize(size_line, sizes[1])?,
    );
    if rows != cols || rows == 0 {
        return Err(file_error(
            path,
            Some(size_line),
            format!("a {rows} × {cols} matrix: bridge matrices are square and not empty"),
        ));
    }
    pbi_param::limits::DOFS
        .check(
            "size",
            rows,
            rows as f64,
            "pbi holds a bridge's matrices dense; condense the model in the FE program, or \
             give its modes as a modal bridge (docs/external-bridges.md)",
        )
        .map_err(|e| file_error(path, Some(size_line), format!("the size line: {e}")))?;
    let mut a = Mat::zeros(rows, cols);
    if coordinate {
        // Where each entry was given: an entry listed twice would be summed by a reader that
        // adds duplicates; here it is refused.
        let mut seen = std::collections::HashMap::new();
        let entries = parse_usize(size_line, sizes[2])?;
        let mut count = 0;
        for (line, text) in data {
            let w: Vec<&str> = text.split_whitespace().collect();
            if w.len() != 3 {
                return Err(file_error(
                    path,
                    Some(line),
                    "an entry is `row column value`",
                ));
            }
            let (i, j, v) = (
                parse_usize(line, w[0])?,
                parse_usize(line, w[1])?,
                parse_f64(line, w[2])?,
            );
            if !(1..=rows).contains(&i) || !(1..=cols).contains(&j) {
                return Err(file_error(
                    path,
                    Some(line),
                    format!(
                        "entry ({i}, {j}) is outside the {rows} × {cols} matrix (indices from 1)"
                    ),
                ));
            }
            if symmetric && i < j {
                return Err(file_error(
                    path,
                    Some(line),
                    format!(
                        "entry ({i}, {j}) is in the upper triangle: a `symmetric` Matrix Market \
                         file lists the lower triangle only (row ≥ column), each off-diagonal \
                         entry once; give ({j}, {i}) instead, or write the file as `general`"
                    ),
                ));
            }
            if let Some(first) = seen.insert((i, j), line) {
                return Err(file_error(
                    path,
                    Some(line),
                    format!("entry ({i}, {j}) is listed twice (first on line {first})"),
                ));
            }
            a[(i - 1, j - 1)] = v;
            if symmetric && i != j {
                a[(j - 1, i - 1)] = v;
            }
            count += 1;
        }
        if count != entries {
            return Err(file_error(
                path,
                Some(size_line),
                format!("the size line announces {entries} entries, the file has {count}"),
            ));
        }
    } else {
        // Column-major; a symmetric array lists the lower triangle.
        let mut cells = Vec::new();
        for (line, text) in data {
            for w in text.split_whitespace() {
                cells.push((line, parse_f64(line, w)?));
            }
        }
        let want = if symmetric {
            rows * (rows + 1) / 2
        } else {
            rows * cols
        };
        if cells.len() != want {
            return Err(file_error(
                path,
                Some(size_line),
                format!(
                    "an array of {rows} × {cols} needs {want} values, the file has {}",
                    cells.len()
                ),
            ));
        }
        let mut it = cells.into_iter();
        for j in 0..cols {
            for i in (if symmetric { j } else { 0 })..rows {
                let v = it.next().expect("counted").1;
                a[(i, j)] = v;
                if symmetric {
                    a[(j, i)] = v;
                }
            }
        }
    }
    Ok(a)
}

/// Checks that `a` is symmetric to 1e-9 of its largest entry.
pub(super) fn check_symmetric(path: &Path, a: &Mat<f64>) -> Result<(), BeamError> {
    let n = a.nrows();
    let big = (0..n)
        .flat_map(|i| (0..n).map(move |j| (i, j)))
        .fold(0.0f64, |m, (i, j)| m.max(a[(i, j)].abs()));
    for j in 0..n {
        for i in j + 1..n {
            if (a[(i, j)] - a[(j, i)]).abs() > 1e-9 * big {
                return Err(file_error(
                    path,
                    None,
                    format!(
                        "not symmetric: entry ({}, {}) = {:e} but ({}, {}) = {:e}",
                        i + 1,
                        j + 1,
                        a[(i, j)],
                        j + 1,
                        i + 1,
                        a[(j, i)]
                    ),
                ));
            }
        }
    }
    Ok(())
}

pub(super) fn check_positive_definite(
    path: &Path,
    a: &Mat<f64>,
    what: &str,
) -> Result<(), BeamError> {
    a.llt(Side::Lower).map(|_| ()).map_err(|_| {
        file_error(
            path,
            None,
            format!(
                "the {what} matrix is not positive definite{}",
                match what {
                    "stiffness" => " (is the structure supported against rigid-body motion?)",
                    _ => "",
                }
            ),
        )
    })
}

/// Checks that the symmetric `a` has no eigenvalue below −1e-12 of its largest in magnitude
/// (a damping matrix that is not positive semi-definite feeds energy into the structure).
pub(super) fn check_positive_semi_definite(
    path: &Path,
    a: &Mat<f64>,
    what: &str,
) -> Result<(), BeamError> {
    let eig = a.self_adjoint_eigenvalues(Side::Lower).map_err(|e| {
        file_error(
            path,
            None,
            format!("the {what} matrix: no eigenvalues ({e:?})"),
        )
    })?;
    let big = eig.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let low = eig.iter().copied().fold(f64::INFINITY, f64::min);
    if low < -1e-12 * big {
        return Err(file_error(
            path,
            None,
            format!(
                "the {what} matrix is not positive semi-definite: its smallest eigenvalue is \
                 {low:e} (largest in magnitude {big:e}); a negative one would feed energy into \
                 the structure"
            ),
        ));
    }
    Ok(())
}

/// `a` as a Matrix Market file (`coordinate real symmetric`: the nonzero lower triangle).
pub fn matrix_market(a: &Mat<f64>) -> String {
    let n = a.nrows();
    let mut entries = Vec::new();
    for j in 0..n {
        for i in j..n {
            if a[(i, j)] != 0.0 {
                entries.push(format!("{} {} {:e}", i + 1, j + 1, a[(i, j)]));
            }
        }
    }
    format!(
        "%%MatrixMarket matrix coordinate real symmetric\n% written by pbi (fe-beam)\n{n} {n} {}\n{}\n",
        entries.len(),
        entries.join("\n")
    )
}
