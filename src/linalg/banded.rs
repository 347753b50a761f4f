//! Band matrices in compact storage: matrix–vector products and an LU factorisation with partial pivoting that
//! only touches the band (cost $O(n\,k_l(k_l+k_u))$ instead of $O(n^3)$).
//!
//! Rotor matrices have half-bandwidth 7 (two nodes of four DOFs per element), so factorising
//! $K - \sigma M$ costs a few microseconds; this is what makes shift-invert Krylov solvers fast.
//! The rotor's matrices live in this storage from assembly on (memory and time linear in the
//! mesh); [`Banded::to_dense`] makes a dense copy only for the dense reference solver, after a
//! size check.

use faer::Mat;
use multiversion::multiversion;

use crate::error::{Error, Result};
use crate::memory;

/// Lower and upper bandwidth of a dense matrix (largest `i - j` and `j - i` with a nonzero entry).
pub fn bandwidths(a: &Mat<f64>) -> (usize, usize) {
    let (mut kl, mut ku) = (0, 0);
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            if a[(i, j)] != 0.0 {
                if i > j {
                    kl = kl.max(i - j);
                } else {
                    ku = ku.max(j - i);
                }
            }
        }
    }
    (kl, ku)
}

/// Lower and upper bandwidth of a matrix.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Band {
    /// Largest `i - j` of a nonzero entry.
    pub lower: usize,
    /// Largest `j - i` of a nonzero entry.
    pub upper: usize,
}

impl Band {
    /// Band of a dense matrix (scans every entry).
    pub fn of(a: &Mat<f64>) -> Self {
        let (lower, upper) = bandwidths(a);
        Self { lower, upper }
    }

    /// The band that contains both.
    pub fn union(self, other: Band) -> Self {
        Self {
            lower: self.lower.max(other.lower),
            upper: self.upper.max(other.upper),
        }
    }
}

/// A square band matrix in compact row storage, for fast products.
#[derive(Debug, Clone)]
pub struct Banded {
    n: usize,
    band: Band,
    /// row i holds columns i - lower ..= i + upper
    data: Vec<f64>,
    /// the same entries by diagonal: `diagonals[(d + lower)·n + i]` = A[i, i + d], so that a
    /// product is a few long vectorisable sweeps instead of many 15-term dot products
    diagonals: Vec<f64>,
}

impl Banded {
    fn new(n: usize, band: Band, data: Vec<f64>) -> Self {
        let w = band.lower + band.upper + 1;
        let mut diagonals = vec![0.0; w * n];
        for i in 0..n {
            for j in i.saturating_sub(band.lower)..(i + band.upper + 1).min(n) {
                diagonals[(j + band.lower - i) * n + i] = data[i * w + j + band.lower - i];
            }
        }
        Self {
            n,
            band,
            data,
            diagonals,
        }
    }

    /// Copy the band of a dense square matrix. Entries outside `band` are ignored: the caller
    /// guarantees there are none (rotor matrices are element- and node-local).
    pub fn from_dense(a: &Mat<f64>, band: Band) -> Self {
        let n = a.nrows();
        let w = band.lower + band.upper + 1;
        let mut data = vec![0.0; n * w];
        for i in 0..n {
            for j in i.saturating_sub(band.lower)..(i + band.upper + 1).min(n) {
                data[i * w + j + band.lower - i] = a[(i, j)];
            }
        }
        Self::new(n, band, data)
    }

    /// Scaled copy, `c A`.
    pub fn scaled(&self, c: f64) -> Self {
        Self {
            n: self.n,
            band: self.band,
            data: self.data.iter().map(|v| c * v).collect(),
            diagonals: self.diagonals.iter().map(|v| c * v).collect(),
        }
    }

    /// Add `value` to entry (`i`, `j`), which must lie inside the band.
    pub fn add(&mut self, i: usize, j: usize, value: f64) -> Result<()> {
        let inside =
            i < self.n && j < self.n && i <= j + self.band.lower && j <= i + self.band.upper;
        if !inside {
            return Err(Error::numerical(
                "band matrix",
                format!("entry ({i}, {j}) lies outside the band"),
            ));
        }
        let w = self.band.lower + self.band.upper + 1;
        self.data[i * w + j + self.band.lower - i] += value;
        self.diagonals[(j + self.band.lower - i) * self.n + i] += value;
        Ok(())
    }

    /// Entry (`i`, `j`); zero outside the band.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        let inside =
            i < self.n && j < self.n && i <= j + self.band.lower && j <= i + self.band.upper;
        if inside {
            let w = self.band.lower + self.band.upper + 1;
            self.data[i * w + j + self.band.lower - i]
        } else {
            0.0
        }
    }

    /// Zero matrix of size `n` with room for `band`.
    pub fn zeros(n: usize, band: Band) -> Self {
        Self::new(n, band, vec![0.0; n * (band.lower + band.upper + 1)])
    }

    /// Bytes a band matrix of size `n` with `band` occupies (row and diagonal copies).
    pub fn bytes_for(n: usize, band: Band) -> f64 {
        2.0 * 8.0 * n as f64 * (band.lower + band.upper + 1) as f64
    }

    /// Dense copy, refused (with the memory it would need) when it does not fit.
    pub fn to_dense(&self) -> Result<Mat<f64>> {
        let n = self.n;
        memory::check(
            "dense solver",
            format!("{n} DOFs"),
            "a dense copy of the system matrices",
            8.0 * 8.0 * (n as f64) * (n as f64),
        )?;
        let mut a = Mat::<f64>::zeros(n, n);
        for i in 0..n {
            let (lo, row) = self.row(i);
            for (t, v) in row.iter().enumerate() {
                a[(i, lo + t)] = *v;
            }
        }
        Ok(a)
    }

    /// The submatrix on rows and columns `idx` (strictly increasing), in the band of its
    /// nonzero entries.
    pub fn submatrix(&self, idx: &[usize]) -> Self {
        let m = idx.len();
        let w = self.band.lower.max(self.band.upper);
        // entries (a, b) with |idx[a] - idx[b]| <= w, hence |a - b| <= w
        let entry = |a: usize, b: usize| self.get(idx[a], idx[b]);
        let mut band = Band { lower: 0, upper: 0 };
        for a in 0..m {
            for b in a.saturating_sub(w)..(a + w + 1).min(m) {
                if entry(a, b) != 0.0 {
                    if a > b {
                        band.lower = band.lower.max(a - b);
                    } else {
                        band.upper = band.upper.max(b - a);
                    }
                }
            }
        }
        let wo = band.lower + band.upper + 1;
        let mut data = vec![0.0; m * wo];
        for a in 0..m {
            for b in a.saturating_sub(band.lower)..(a + band.upper + 1).min(m) {
                data[a * wo + b + band.lower - a] = entry(a, b);
            }
        }
        Self::new(m, band, data)
    }

    /// Symmetric to within `tolerance` (absolute) in every entry of the band.
    pub fn is_symmetric_within(&self, tolerance: f64) -> bool {
        let w = self.band.lower.max(self.band.upper);
        (0..self.n).all(|i| {
            (i.saturating_sub(w)..i).all(|j| (self.get(i, j) - self.get(j, i)).abs() <= tolerance)
        })
    }

    /// Diagonal entry `i`.
    pub fn diagonal(&self, i: usize) -> f64 {
        self.get(i, i)
    }

    /// $\sum_i c_i A_i$ of band matrices of one size, stored in the union of their bands.
    pub fn combination(terms: &[(f64, &Banded)]) -> Result<Self> {
        let Some(first) = terms.first() else {
            return Err(Error::numerical("band matrix", "empty combination"));
        };
        let n = first.1.n;
        let band = terms.iter().fold(first.1.band, |b, (_, a)| b.union(a.band));
        if terms.iter().any(|(_, a)| a.n != n) {
            return Err(Error::numerical("band matrix", "terms differ in size"));
        }
        let w = band.lower + band.upper + 1;
        if terms.iter().all(|(_, a)| a.band == band) {
            // one layout: both storages are sums of whole arrays (vectorised; no index per entry)
            let sum = |of: fn(&Banded) -> &[f64]| {
                let mut out = vec![0.0; n * w];
                for (c, a) in terms.iter().filter(|(c, _)| *c != 0.0) {
                    for (o, v) in out.iter_mut().zip(of(a)) {
                        *o += c * v;
                    }
                }
                out
            };
            return Ok(Self {
                n,
                band,
                data: sum(|a| &a.data),
                diagonals: sum(|a| &a.diagonals),
            });
        }
        let mut data = vec![0.0; n * w];
        for (c, a) in terms {
            if *c == 0.0 {
                continue;
            }
            let wa = a.band.lower + a.band.upper + 1;
            for i in 0..n {
                let lo = i.saturating_sub(a.band.lower);
                let hi = (i + a.band.upper + 1).min(n);
                for j in lo..hi {
                    data[i * w + j + band.lower - i] += c * a.data[i * wa + j + a.band.lower - i];
                }
            }
        }
        Ok(Self::new(n, band, data))
    }

    /// Largest absolute entry.
    pub fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0, |m, v| m.max(v.abs()))
    }

    /// Matrix size.
    pub fn size(&self) -> usize {
        self.n
    }

    /// The band.
    pub fn band(&self) -> Band {
        self.band
    }

    /// Row `i` inside the band: the first column index and the stored entries.
    pub fn row(&self, i: usize) -> (usize, &[f64]) {
        let (n, lo_w) = (self.n, self.band.lower);
        let w = lo_w + self.band.upper + 1;
        let lo = i.saturating_sub(lo_w);
        let hi = (i + self.band.upper + 1).min(n);
        let off = i * w + lo + lo_w - i;
        (lo, &self.data[off..off + (hi - lo)])
    }

    /// `y = A x`.
    pub fn mul_into(&self, x: &[f64], y: &mut [f64]) {
        y.iter_mut().for_each(|v| *v = 0.0);
        self.mul_add(1.0, x, y);
    }

    /// `y += alpha A x`.
    pub fn mul_add(&self, alpha: f64, x: &[f64], y: &mut [f64]) {
        band_mul_add(self, alpha, x, y);
    }
}

/// [`Banded::mul_add`], compiled for the baseline and for AVX2 + FMA and chosen at run time
/// ([`super::cpu`]); both copies do the same operations in the same order.
#[multiversion(targets("x86_64+avx2+fma"))]
fn band_mul_add(m: &Banded, alpha: f64, x: &[f64], y: &mut [f64]) {
    if alpha == 0.0 || m.n == 0 {
        return;
    }
    let n = m.n;
    let lower = m.band.lower as isize;
    for (k, diag) in m.diagonals.chunks_exact(n).enumerate() {
        let d = k as isize - lower; // column offset j − i
        let (i0, i1) = (
            (-d).max(0) as usize,
            (n as isize - d.max(0)).max(0) as usize,
        );
        if i1 <= i0 {
            continue;
        }
        let xs = &x[(i0 as isize + d) as usize..(i1 as isize + d) as usize];
        for ((yi, a), xv) in y[i0..i1].iter_mut().zip(&diag[i0..i1]).zip(xs) {
            *yi += alpha * a * xv;
        }
    }
}

/// Accumulates entries into band storage (row copy only) and makes the [`Banded`] at the end:
/// the assembly's path, with one bounds check per entry and the diagonal copy built once.
#[derive(Debug, Clone)]
pub struct BandAssembler {
    n: usize,
    band: Band,
    data: Vec<f64>,
}

impl BandAssembler {
    /// Zero matrix of size `n` with room for `band`.
    pub fn new(n: usize, band: Band) -> Self {
        Self {
            n,
            band,
            data: vec![0.0; n * (band.lower + band.upper + 1)],
        }
    }

    /// Add `value` to entry (`i`, `j`), which must lie inside the band.
    #[inline]
    pub fn add(&mut self, i: usize, j: usize, value: f64) -> Result<()> {
        let (lower, upper) = (self.band.lower, self.band.upper);
        if i >= self.n || j >= self.n || i > j + lower || j > i + upper {
            return Err(Error::numerical(
                "band matrix",
                format!("entry ({i}, {j}) lies outside the band"),
            ));
        }
        self.data[i * (lower + upper + 1) + j + lower - i] += value;
        Ok(())
    }

    /// The assembled matrix.
    pub fn finish(self) -> Banded {
        Banded::new(self.n, self.band, self.data)
    }
}

/// `y += A x + B z` in one sweep over the diagonals (falls back to two products when the
/// bands or sizes differ); compiled for the baseline and for AVX2 + FMA, chosen at run time.
#[multiversion(targets("x86_64+avx2+fma"))]
pub fn mul_add_pair(a: &Banded, x: &[f64], b: &Banded, z: &[f64], y: &mut [f64]) {
    if a.n != b.n || a.band != b.band {
        a.mul_add(1.0, x, y);
        b.mul_add(1.0, z, y);
        return;
    }
    let n = a.n;
    let lower = a.band.lower as isize;
    for (k, (da, db)) in a
        .diagonals
        .chunks_exact(n)
        .zip(b.diagonals.chunks_exact(n))
        .enumerate()
    {
        let d = k as isize - lower;
        let (i0, i1) = (
            (-d).max(0) as usize,
            (n as isize - d.max(0)).max(0) as usize,
        );
        if i1 <= i0 {
            continue;
        }
        let (j0, j1) = ((i0 as isize + d) as usize, (i1 as isize + d) as usize);
        for ((((yi, av), bv), xv), zv) in y[i0..i1]
            .iter_mut()
            .zip(&da[i0..i1])
            .zip(&db[i0..i1])
            .zip(&x[j0..j1])
            .zip(&z[j0..j1])
        {
            *yi += av * xv + bv * zv;
        }
    }
}

/// Size and union band of the terms of a linear combination (all of one size).
fn combined_shape(terms: &[(f64, &Banded)], routine: &'static str) -> Result<(usize, Band)> {
    let Some((_, first)) = terms.first() else {
        return Err(Error::numerical(routine, "no matrix to factorise"));
    };
    if terms.iter().any(|(_, a)| a.n != first.n) {
        return Err(Error::numerical(routine, "terms differ in size"));
    }
    Ok((
        first.n,
        terms.iter().fold(first.band, |b, (_, a)| b.union(a.band)),
    ))
}

/// Threshold of [`BandedLu::factor`]: the diagonal stays the pivot while it is at least this
/// fraction of the largest candidate (the usual choice of sparse direct solvers; the growth of
/// the factors stays bounded by $(1 + 1/\tau)$ per step, and the solve's accuracy is tested
/// against dense partial pivoting).
pub const PIVOT_THRESHOLD: f64 = 0.1;

/// LU factorisation $PA = LU$ of a band matrix with partial pivoting (LAPACK `gbtrf` layout:
/// row pivoting widens the upper band of $U$ to `lower + upper`).
#[derive(Debug, Clone)]
pub struct BandedLu {
    n: usize,
    kl: usize,
    /// upper bandwidth of U including fill
    ku_fill: usize,

    /// row i holds columns i - kl ..= i + ku_fill
    width: usize,
    data: Vec<f64>,
    pivots: Vec<usize>,
    /// the multipliers of L by column, contiguous: `lower[k·kl + t]` = L[k + 1 + t, k]
    lower: Vec<f64>,
    /// U's actual upper bandwidth (≤ `ku_fill`; the original upper band if no row was swapped)
    ku_used: usize,
    /// true when some pivot row differs from the diagonal row
    swapped: bool,
    /// symmetric scaling $D$: the factors are those of $DAD$ (empty: none)
    scale: Vec<f64>,
    /// L by rows when no row was swapped: `lower_rows[i·kl + t]` = L[i, i − kl + t]
    lower_rows: Vec<f64>,
    /// 1 / U[i, i]
    inv_diag: Vec<f64>,
    /// U by rows divided by its diagonal: `upper_rows[k·ku_used + t]` = U[k, k + 1 + t] / U[k, k]
    upper_rows: Vec<f64>,
}

impl BandedLu {
    #[inline]
    fn at(&self, i: usize, j: usize) -> usize {
        i * self.width + j + self.kl - i
    }

    /// Unfactorised storage holding $\sum_i c_i A_i$ (one size), and the union of the bands.
    fn filled(terms: &[(f64, &Banded)]) -> Result<(Self, Band)> {
        let (n, band) = combined_shape(terms, "banded LU")?;
        let mut lu = Self::empty(n, band);
        for (c, a) in terms {
            if *c == 0.0 {
                continue;
            }
            for i in 0..n {
                let (lo, row) = a.row(i);
                let start = lu.at(i, lo);
                for (x, v) in lu.data[start..start + row.len()].iter_mut().zip(row) {
                    *x += c * v;
                }
            }
        }
        Ok((lu, band))
    }

    /// Factorise the linear combination $\sum_i c_i A_i$ of band matrices with plain partial
    /// pivoting (no scaling; see [`BandedLu::factor`] for the scaled variant).
    pub fn factor_combination(terms: &[(f64, &Banded)]) -> Result<Self> {
        let (mut lu, _) = Self::filled(terms)?;
        lu.eliminate(1.0)?;
        lu.set_upper_rows();
        Ok(lu)
    }

    /// Factorise a band matrix given in band storage, with threshold pivoting
    /// ([`PIVOT_THRESHOLD`]) after the symmetric scaling
    /// $D = \mathrm{diag}(|a_{ii}|^{-1/2})$ (rotor matrices mix translations and rotations, whose
    /// entries differ by orders of magnitude: unscaled, partial pivoting swaps most rows and
    /// doubles U's bandwidth; scaled, it rarely swaps). A zero diagonal entry is left unscaled.
    pub fn factor(a: &Banded) -> Result<Self> {
        Self::factor_terms(&[(1.0, a)])
    }

    /// [`BandedLu::factor`] of $\sum_i c_i A_i$, filled straight from the terms (no combined
    /// matrix is built).
    pub fn factor_terms(terms: &[(f64, &Banded)]) -> Result<Self> {
        let (mut lu, band) = Self::filled(terms)?;
        let n = lu.n;
        let scale: Vec<f64> = (0..n)
            .map(|i| {
                let d = lu.data[lu.at(i, i)].abs();
                if d > 0.0 && d.is_finite() {
                    1.0 / d.sqrt()
                } else {
                    1.0
                }
            })
            .collect();
        for i in 0..n {
            let (j0, j1) = (i.saturating_sub(band.lower), (i + band.upper + 1).min(n));
            let start = lu.at(i, j0);
            for (x, sj) in lu.data[start..start + j1 - j0]
                .iter_mut()
                .zip(&scale[j0..j1])
            {
                *x *= scale[i] * sj;
            }
        }
        lu.eliminate(PIVOT_THRESHOLD)?;
        if lu.swapped {
            lu.scale = scale;
        } else {
            // DAD = LU  ⇔  A = (D⁻¹LD)(D⁻¹UD⁻¹): fold the scaling into the factors
            let d = &scale;
            let inv: Vec<f64> = d.iter().map(|x| 1.0 / x).collect();
            let kl = lu.kl;
            for i in 0..n {
                let j0 = i.saturating_sub(kl);
                let row = &mut lu.lower_rows[i * kl + j0 + kl - i..(i + 1) * kl];
                for (x, dj) in row.iter_mut().zip(&d[j0..i]) {
                    *x *= dj * inv[i];
                }
                let j1 = (i + lu.ku_used).min(n - 1);
                let start = lu.at(i, i);
                for (x, ij) in lu.data[start..=start + j1 - i].iter_mut().zip(&inv[i..=j1]) {
                    *x *= inv[i] * ij;
                }
                lu.inv_diag[i] = 1.0 / lu.data[start];
            }
        }
        lu.set_upper_rows();
        Ok(lu)
    }

    fn empty(n: usize, band: Band) -> Self {
        let kl = band.lower;
        let ku_fill = (band.upper + kl).min(n.saturating_sub(1));
        let width = kl + ku_fill + 1;
        Self {
            n,
            kl,
            ku_fill,
            width,
            data: vec![0.0; n * width],
            pivots: vec![0; n],
            lower: Vec::new(),
            ku_used: ku_fill,
            swapped: false,
            scale: Vec::new(),
            lower_rows: Vec::new(),
            inv_diag: Vec::new(),
            upper_rows: Vec::new(),
        }
    }

    /// U's rows over its diagonal, for the back substitution (after any scaling was folded in).
    fn set_upper_rows(&mut self) {
        let (n, ku) = (self.n, self.ku_used);
        self.upper_rows = vec![0.0; n * ku];
        for k in 0..n {
            let jmax = (k + ku).min(n - 1);
            let row = self.at(k, k);
            let d = self.inv_diag[k];
            for (x, u) in self.upper_rows[k * ku..k * ku + jmax - k]
                .iter_mut()
                .zip(&self.data[row + 1..=row + jmax - k])
            {
                *x = u * d;
            }
        }
    }

    /// Gaussian elimination with partial pivoting on the filled band.
    fn eliminate(&mut self, threshold: f64) -> Result<()> {
        let (n, kl, ku_fill) = (self.n, self.kl, self.ku_fill);
        let lu = self;
        // largest magnitude, and NaN when some entry is not finite (x·0 is NaN for ±∞ and NaN),
        // in eight independent lanes: one running maximum waited for every entry
        let (mut top, mut poison) = ([0.0f64; 8], [0.0f64; 8]);
        let mut chunks = lu.data.chunks_exact(8);
        for c in &mut chunks {
            for t in 0..8 {
                top[t] = top[t].max(c[t].abs());
                poison[t] += c[t] * 0.0;
            }
        }
        for (t, v) in chunks.remainder().iter().enumerate() {
            top[t] = top[t].max(v.abs());
            poison[t] += v * 0.0;
        }
        let norm = top.iter().fold(0.0f64, |m, v| m.max(*v));
        if poison.iter().any(|p| *p != 0.0) || !norm.is_finite() {
            return Err(Error::numerical(
                "banded LU",
                "matrix has non-finite entries",
            ));
        }
        for k in 0..n {
            let last = (k + kl).min(n - 1);
            let (mut p, mut best) = (k, lu.data[lu.at(k, k)].abs());
            for i in k + 1..=last {
                let v = lu.data[lu.at(i, k)].abs();
                if v > best {
                    best = v;
                    p = i;
                }
            }
            // threshold pivoting: keep the diagonal while it is within the threshold of the largest
            let diag = lu.data[lu.at(k, k)].abs();
            if p != k && diag > 0.0 && diag >= threshold * best {
                p = k;
                best = diag;
            }
            if best <= 1e-14 * norm || best == 0.0 {
                return Err(Error::numerical(
                    "banded LU",
                    format!("matrix is singular to working precision (pivot {k} of {n})"),
                ));
            }
            lu.pivots[k] = p;
            let jmax = (k + ku_fill).min(n - 1);
            if p != k {
                for j in k..=jmax {
                    let (a, b) = (lu.at(k, j), lu.at(p, j));
                    lu.data.swap(a, b);
                }
            }
            let krow = lu.at(k, k);
            let inv_pivot = 1.0 / lu.data[krow];
            for i in k + 1..=last {
                let ik = lu.at(i, k);
                let l = lu.data[ik] * inv_pivot;
                lu.data[ik] = l;
                if l != 0.0 {
                    // row i lies after row k's stretch in storage: split to update it as a slice
                    let len = jmax - k;
                    let (head, tail) = lu.data.split_at_mut(ik + 1);
                    for (x, u) in tail[..len].iter_mut().zip(&head[krow + 1..krow + 1 + len]) {
                        *x -= l * u;
                    }
                }
            }
        }
        // solve-friendly copies: L by column, and U's real width
        lu.lower = vec![0.0; n * kl];
        let mut ku_used = 0;
        for k in 0..n {
            for t in 0..kl.min(n - 1 - k) {
                lu.lower[k * kl + t] = lu.data[lu.at(k + 1 + t, k)];
            }
            for j in (k + 1..=(k + ku_fill).min(n - 1)).rev() {
                if lu.data[lu.at(k, j)] != 0.0 {
                    ku_used = ku_used.max(j - k);
                    break;
                }
            }
        }
        lu.ku_used = ku_used;
        lu.swapped = lu.pivots.iter().enumerate().any(|(k, &p)| p != k);
        if !lu.swapped {
            lu.lower_rows = vec![0.0; n * kl];
            for i in 0..n {
                for j in i.saturating_sub(kl)..i {
                    lu.lower_rows[i * kl + j + kl - i] = lu.data[lu.at(i, j)];
                }
            }
        }
        lu.inv_diag = (0..n).map(|k| 1.0 / lu.data[lu.at(k, k)]).collect();
        Ok(())
    }

    /// Solve $A x = b$ in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        lu_solve_in_place(self, b);
    }
}

/// [`BandedLu::solve_in_place`], compiled for the baseline and for AVX2 + FMA and chosen at run
/// time ([`super::cpu`]): hardware fused multiply–adds or the runtime's exactly rounded software
/// ones, the same bits either way.
#[multiversion(targets("x86_64+avx2+fma"))]
fn lu_solve_in_place(lu: &BandedLu, b: &mut [f64]) {
    let (n, kl) = (lu.n, lu.kl);
    for (bi, d) in b.iter_mut().zip(&lu.scale) {
        *bi *= d;
    }
    if lu.swapped {
        for k in 0..n {
            let p = lu.pivots[k];
            if p != k {
                b.swap(k, p);
            }
            let bk = b[k];
            if bk != 0.0 {
                let m = kl.min(n - 1 - k);
                let l = &lu.lower[k * kl..k * kl + m];
                for (bi, li) in b[k + 1..k + 1 + m].iter_mut().zip(l) {
                    *bi -= li * bk;
                }
            }
        }
    } else {
        // row-oriented, the terms added oldest first as one chain of fused multiply–adds:
        // the term that waits for b[i − 1] is the last, so rows follow each other one FMA
        // latency apart (a sum split in partial sums would put three operations after it)
        let head = if kl == RIM { n.min(kl) } else { n };
        for i in 1..head {
            let k0 = i.saturating_sub(kl);
            let row = &lu.lower_rows[i * kl + k0 + kl - i..(i + 1) * kl];
            b[i] = fma_chain(b[i], row, &b[k0..i]);
        }
        if kl == RIM && n > kl {
            forward_rim(&lu.lower_rows, b);
        }
    }
    // the same for U over its diagonal, nearest column last: b[k] = b[k]/U_kk − Σ U'_kj b[j]
    let ku = lu.ku_used;
    let tail = if ku == RIM { n.saturating_sub(ku) } else { 0 };
    for k in (tail..n).rev() {
        let jmax = (k + ku).min(n - 1);
        let row = &lu.upper_rows[k * ku..k * ku + jmax - k];
        b[k] = fma_chain_reversed(b[k] * lu.inv_diag[k], row, &b[k + 1..=jmax]);
    }
    if tail > 0 {
        backward_rim(&lu.upper_rows, &lu.inv_diag, b, tail);
    }
    for (bi, d) in b.iter_mut().zip(&lu.scale) {
        *bi *= d;
    }
}

/// $t - \sum_j a_j b_j$ as one chain of fused multiply–adds in index order (the last term
/// enters last).
#[inline(always)]
fn fma_chain(t: f64, a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(t, |acc, (x, y)| (-x).mul_add(*y, acc))
}

/// The half-bandwidth of a 2-node beam mesh with 4 DOFs per node, for which the triangular
/// sweeps have unrolled versions.
const RIM: usize = 7;

/// Forward sweep of rows `RIM..` of a unit lower factor with `RIM` sub-diagonals (rows by
/// [`BandedLu::lower_rows`]). The last `RIM` solutions are carried in registers, a ring
/// indexed by constants in blocks of `RIM` rows, so a row waits for the one before by one
/// fused multiply–add, not by a store and a reload.
#[inline(always)]
fn forward_rim(lower_rows: &[f64], b: &mut [f64]) {
    let n = b.len();
    // w[(j + t) % RIM] = b[i + j − RIM + t] at row i + j of the block starting at i
    let mut w: [f64; RIM] = b[..RIM].try_into().expect("n > RIM");
    let mut i = RIM;
    while i + RIM <= n {
        let rows: &[f64; RIM * RIM] = lower_rows[i * RIM..(i + RIM) * RIM]
            .try_into()
            .expect("RIM entries per row");
        for j in 0..RIM {
            let mut acc = b[i + j];
            for t in 0..RIM {
                acc = (-rows[j * RIM + t]).mul_add(w[(j + t) % RIM], acc);
            }
            w[j] = acc;
            b[i + j] = acc;
        }
        i += RIM;
    }
    for r in i..n {
        let row = &lower_rows[r * RIM..(r + 1) * RIM];
        b[r] = fma_chain(b[r], row, &b[r - RIM..r]);
    }
}

/// Back substitution of rows `0..tail` (all rows below done) with `RIM` super-diagonals over
/// the diagonal (rows by [`BandedLu::upper_rows`]), solutions carried in registers as in
/// [`forward_rim`].
#[inline(always)]
fn backward_rim(upper_rows: &[f64], inv_diag: &[f64], b: &mut [f64], tail: usize) {
    // w[(t + RIM − j) % RIM] = b[top − j + t] at row top − 1 − j of the block below `top`
    let mut w: [f64; RIM] = b[tail..tail + RIM].try_into().expect("RIM rows below");
    let mut top = tail;
    while top >= RIM {
        let k0 = top - RIM;
        let rows: &[f64; RIM * RIM] = upper_rows[k0 * RIM..top * RIM]
            .try_into()
            .expect("RIM entries per row");
        for j in 0..RIM {
            let k = top - 1 - j;
            let row = &rows[(k - k0) * RIM..(k - k0 + 1) * RIM];
            let mut acc = b[k] * inv_diag[k];
            for t in (0..RIM).rev() {
                acc = (-row[t]).mul_add(w[(t + RIM - j) % RIM], acc);
            }
            w[RIM - 1 - j] = acc;
            b[k] = acc;
        }
        top = k0;
    }
    for k in (0..top).rev() {
        let row = &upper_rows[k * RIM..(k + 1) * RIM];
        b[k] = fma_chain_reversed(b[k] * inv_diag[k], row, &b[k + 1..=k + RIM]);
    }
}

/// As [`fma_chain`], in reverse index order (the first term enters last).
#[inline(always)]
fn fma_chain_reversed(t: f64, a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .rev()
        .fold(t, |acc, (x, y)| (-x).mul_add(*y, acc))
}

/// Cholesky factorisation $A = LL^T$ of a symmetric positive definite band matrix (half-bandwidth
/// `kl`): half the storage and a third of the solve work of [`BandedLu`], no pivoting.
#[derive(Debug, Clone)]
pub struct BandedCholesky {
    n: usize,
    kl: usize,
    /// row i holds L[i, i - kl ..= i] (entries left of column 0 are zero padding)
    data: Vec<f64>,
    /// 1 / L[i, i]
    inv_diag: Vec<f64>,
}

impl BandedCholesky {
    /// Factorise $\sum_i c_i A_i$ (symmetric; only the lower band is read). Fails if the
    /// combination is not numerically positive definite.
    pub fn factor_combination(terms: &[(f64, &Banded)]) -> Result<Self> {
        let (n, band) = combined_shape(terms, "banded Cholesky")?;
        let kl = band.lower.max(band.upper);
        let w = kl + 1;
        let mut data = vec![0.0; n * w];
        for (c, a) in terms {
            if *c == 0.0 {
                continue;
            }
            for i in 0..n {
                let (lo, row) = a.row(i);
                for (j, v) in (lo..=i).zip(row) {
                    data[i * w + j + kl - i] += c * v;
                }
            }
        }
        let not_pd = |i: usize| {
            Err(Error::numerical(
                "banded Cholesky",
                format!("matrix is not positive definite (pivot {i} of {n})"),
            ))
        };
        for i in 0..n {
            let diag_in = data[i * w + kl];
            for j in i.saturating_sub(kl)..=i {
                // columns both rows i and j have: max(i, j) - kl ..= j - 1 = i - kl ..= j - 1
                let k0 = i.saturating_sub(kl);
                let mut sum = data[i * w + j + kl - i];
                for k in k0..j {
                    sum -= data[i * w + k + kl - i] * data[j * w + k + kl - j];
                }
                if j == i {
                    if !sum.is_finite() || sum <= 1e-14 * diag_in.abs() {
                        return not_pd(i);
                    }
                    data[i * w + kl] = sum.sqrt();
                } else {
                    data[i * w + j + kl - i] = sum / data[j * w + kl];
                }
            }
        }
        let inv_diag = (0..n).map(|i| 1.0 / data[i * w + kl]).collect();
        Ok(Self {
            n,
            kl,
            data,
            inv_diag,
        })
    }

    /// Solve $A x = b$ in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        cholesky_solve_in_place(self, b);
    }
}

/// [`BandedCholesky::solve_in_place`], compiled for the baseline and for AVX2 + FMA and chosen at
/// run time ([`super::cpu`]); both do the same operations in the same order.
#[multiversion(targets("x86_64+avx2+fma"))]
fn cholesky_solve_in_place(chol: &BandedCholesky, b: &mut [f64]) {
    let (n, kl) = (chol.n, chol.kl);
    let w = kl + 1;
    // forward: the sum over the row is split in two chains, and the division by the
    // diagonal is a multiplication, so that only the last term waits for b[i − 1]
    for i in 0..n {
        let k0 = i.saturating_sub(kl);
        let row = &chol.data[i * w + k0 + kl - i..i * w + kl];
        let (mut s0, mut s1) = (0.0, 0.0);
        let mut pairs = row.chunks_exact(2).zip(b[k0..i].chunks_exact(2));
        for (l, y) in &mut pairs {
            s0 += l[0] * y[0];
            s1 += l[1] * y[1];
        }
        if row.len() % 2 == 1 {
            s0 += row[row.len() - 1] * b[i - 1];
        }
        b[i] = (b[i] - (s0 + s1)) * chol.inv_diag[i];
    }
    for i in (0..n).rev() {
        let xi = b[i] * chol.inv_diag[i];
        b[i] = xi;
        let k0 = i.saturating_sub(kl);
        let row = &chol.data[i * w + k0 + kl - i..i * w + kl];
        for (bk, l) in b[k0..i].iter_mut().zip(row) {
            *bk -= l * xi;
        }
    }
}

/// A factorisation of a band matrix: Cholesky when it is symmetric positive definite, else LU.
#[derive(Debug, Clone)]
pub enum BandFactor {
    /// $LL^T$.
    Cholesky(BandedCholesky),
    /// $PA = LU$.
    Lu(BandedLu),
}

impl BandFactor {
    /// Cholesky if `symmetric` and it succeeds, otherwise LU (whose error reports singularity).
    pub fn factor_combination(terms: &[(f64, &Banded)], symmetric: bool) -> Result<Self> {
        if symmetric && let Ok(c) = BandedCholesky::factor_combination(terms) {
            return Ok(Self::Cholesky(c));
        }
        BandedLu::factor_combination(terms).map(Self::Lu)
    }

    /// Solve $A x = b$ in place.
    pub fn solve_in_place(&self, b: &mut [f64]) {
        match self {
            Self::Cholesky(c) => c.solve_in_place(b),
            Self::Lu(l) => l.solve_in_place(b),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn banded_lu_solves_nonsymmetric_band_system() {
        let n = 30;
        // band matrix (kl = 3, ku = 2) with small diagonal to force pivoting
        let a = Mat::<f64>::from_fn(n, n, |i, j| {
            let d = j as i64 - i as i64;
            if (-3..=2).contains(&d) {
                ((i * 13 + j * 7) % 11) as f64 - 5.0 + if d == 0 { 0.01 } else { 0.0 }
            } else {
                0.0
            }
        });
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
        let mut b = vec![0.0; n];
        let band = Band::of(&a);
        assert_eq!(band, Band { lower: 3, upper: 2 });
        Banded::from_dense(&a, band).mul_into(&x, &mut b);
        let lu = BandedLu::factor_combination(&[(1.0, &Banded::from_dense(&a, band))]).unwrap();
        lu.solve_in_place(&mut b);
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-9, "{i}: {} vs {}", b[i], x[i]);
        }
    }

    /// An entry that is NaN or infinite anywhere in the band (here past the first chunk of eight
    /// stored entries and in the remainder) is refused before elimination, with the reason.
    #[test]
    fn non_finite_entries_are_refused() {
        for n in [3, 20] {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                for at in [0, n / 2, n - 1] {
                    let a = Mat::<f64>::from_fn(n, n, |i, j| {
                        let d = j as i64 - i as i64;
                        match d {
                            0 if i == at => bad,
                            0 => 4.0,
                            -1 | 1 => -1.0,
                            _ => 0.0,
                        }
                    });
                    let err = BandedLu::factor(&Banded::from_dense(&a, Band::of(&a)))
                        .expect_err("a non-finite entry must be refused");
                    assert!(err.to_string().contains("non-finite"), "{err}");
                }
            }
        }
    }

    /// The unrolled sweeps for a half-bandwidth of 7 (a beam mesh's, carried in registers in
    /// blocks of 7 rows) solve as the general ones do: sizes around and between whole blocks,
    /// without swaps (diagonally dominant) and with them (a small diagonal).
    #[test]
    fn band_lu_with_half_bandwidth_seven_solves_at_every_size() {
        for n in [1, 2, 7, 8, 13, 14, 15, 21, 30, 57] {
            for small_diagonal in [false, true] {
                let a = Mat::<f64>::from_fn(n, n, |i, j| {
                    let d = j as i64 - i as i64;
                    if !(-7..=7).contains(&d) {
                        0.0
                    } else if d == 0 {
                        if small_diagonal {
                            1e-3
                        } else {
                            20.0 + i as f64
                        }
                    } else {
                        ((i * 13 + j * 7) % 11) as f64 * 0.25 - 1.25
                    }
                });
                let band = Band::of(&a);
                let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin() + 0.5).collect();
                let mut b = vec![0.0; n];
                Banded::from_dense(&a, band).mul_into(&x, &mut b);
                let lu = BandedLu::factor(&Banded::from_dense(&a, band)).unwrap();
                if n > 1 {
                    // the swapped path is exercised too
                    assert_eq!(lu.swapped, small_diagonal, "n = {n}");
                }
                lu.solve_in_place(&mut b);
                for i in 0..n {
                    let err = (b[i] - x[i]).abs();
                    assert!(
                        err < 1e-10,
                        "n = {n}, small {small_diagonal}, row {i}: {err:e}"
                    );
                }
            }
        }
    }

    /// The scaled, threshold-pivoted factorisation from band storage solves badly scaled
    /// nonsymmetric systems (entries over 12 decades, like translations and rotations) to the
    /// accuracy of dense partial pivoting, with and without row swaps.
    #[test]
    fn scaled_band_lu_solves_badly_scaled_systems() {
        use faer::linalg::solvers::Solve;
        let n = 40;
        for weak_diagonal in [false, true] {
            let a = Mat::<f64>::from_fn(n, n, |i, j| {
                let d = j as i64 - i as i64;
                if !(-4..=3).contains(&d) {
                    return 0.0;
                }
                let si = if i % 4 < 2 { 1e6 } else { 1e-3 };
                let sj = if j % 4 < 2 { 1e6 } else { 1e-3 };
                let base = ((i * 7 + j * 3) % 13) as f64 - 6.0;
                let diag = if d == 0 {
                    if weak_diagonal && i % 5 == 0 {
                        1e-3
                    } else {
                        40.0
                    }
                } else {
                    0.0
                };
                (base + diag) * si * sj
            });
            let band = Band::of(&a);
            let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.37).sin()).collect();
            let mut b = vec![0.0; n];
            let banded = Banded::from_dense(&a, band);
            banded.mul_into(&x, &mut b);
            let lu = BandedLu::factor(&banded).unwrap();
            let mut y = b.clone();
            lu.solve_in_place(&mut y);
            let bm = Mat::<f64>::from_fn(n, 1, |i, _| b[i]);
            let dense = a.partial_piv_lu().solve(&bm);
            let err =
                |v: &dyn Fn(usize) -> f64| (0..n).map(|i| (v(i) - x[i]).abs()).fold(0.0, f64::max);
            let (ours, reference) = (err(&|i| y[i]), err(&|i| dense[(i, 0)]));
            assert!(
                ours <= 10.0 * reference.max(1e-14),
                "weak diagonal {weak_diagonal}: {ours:e} vs dense {reference:e}"
            );
        }
    }

    #[test]
    fn banded_cholesky_solves_spd_system_and_rejects_indefinite() {
        let n = 40;
        // B Bᵀ-like SPD band matrix: diagonally dominant with half-bandwidth 4
        let a = Mat::<f64>::from_fn(n, n, |i, j| {
            let d = i.abs_diff(j);
            if d == 0 {
                10.0 + (i % 3) as f64
            } else if d <= 4 {
                1.0 / (1.0 + d as f64) * if (i + j) % 2 == 0 { 1.0 } else { -1.0 }
            } else {
                0.0
            }
        });
        let band = Band::of(&a);
        let x: Vec<f64> = (0..n).map(|i| (i as f64 * 0.21).cos()).collect();
        let mut b = vec![0.0; n];
        Banded::from_dense(&a, band).mul_into(&x, &mut b);
        let c =
            BandedCholesky::factor_combination(&[(1.0, &Banded::from_dense(&a, band))]).unwrap();
        c.solve_in_place(&mut b);
        for i in 0..n {
            assert!((b[i] - x[i]).abs() < 1e-12, "{i}: {} vs {}", b[i], x[i]);
        }
        // shifting by -12 I makes it indefinite
        let eye = Mat::<f64>::identity(n, n);
        let (ab, eyeb) = (Banded::from_dense(&a, band), Banded::from_dense(&eye, band));
        assert!(BandedCholesky::factor_combination(&[(1.0, &ab), (-12.0, &eyeb)]).is_err());
    }

    #[test]
    fn singular_matrix_is_reported() {
        let a = Mat::<f64>::from_fn(4, 4, |i, j| if i == j && i < 3 { 1.0 } else { 0.0 });
        assert!(
            BandedLu::factor_combination(&[(1.0, &Banded::from_dense(&a, Band::of(&a)))]).is_err()
        );
    }
}
