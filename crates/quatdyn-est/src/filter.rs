//! The linear Kalman filter in four numerical forms with one interface.
//!
//! Model: x_{k+1} = Φ x_k + w, w ~ N(0, Q); z = H x + v, v ~ N(0, R).
//! - `Conventional`: K = P⁻Hᵀ S⁻¹, P⁺ = (I − KH)P⁻ (Gelb 1974, Table 4.2-1).
//! - `Joseph`: P⁺ = (I − KH)P⁻(I − KH)ᵀ + KRKᵀ (Gelb 1974, pp. 305–306; seed 001 "Joseph Stabilized Form").
//! - `Ud`: P = U D Uᵀ, U unit upper triangular; measurement update by Bierman's scalar algorithm after whitening a
//!   correlated R with its Cholesky factor (Bierman 1977, *Factorization Methods for Discrete Sequential
//!   Estimation*, §V.3); time update by Thornton's modified weighted Gram–Schmidt (ibid. §VI.2).
//! - `Srif`: square-root information (R̃ with R̃ᵀR̃ = P⁻¹, z̃ = R̃x): measurement update by Householder
//!   triangularization of [[R̃, z̃], [L⁻¹H, L⁻¹z]] with R = LLᵀ; time update by triangularizing
//!   [[I, 0, 0], [−R̃Φ⁻¹G, R̃Φ⁻¹, z̃]] with Q = GGᵀ (Bierman 1977, §VI.3, p. 121; Dyer & McReynolds 1969).
//!   The last diagonal element of the triangularized measurement array is the whitened residual: its square is
//!   the NIS. Unknown initial components are zero rows of R̃ (infinite variance).

use nalgebra::{DMatrix, DVector};

use crate::error::EstError;

/// The covariance form.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Conventional,
    Joseph,
    Ud,
    Srif,
}

impl Method {
    #[must_use]
    pub fn parse(s: &str) -> Option<Self> {
        match s.to_ascii_lowercase().as_str() {
            "conventional" => Some(Method::Conventional),
            "joseph" => Some(Method::Joseph),
            "ud" | "u-d" => Some(Method::Ud),
            "srif" => Some(Method::Srif),
            _ => None,
        }
    }
}

#[derive(Clone, Debug)]
enum Repr {
    Cov { x: DVector<f64>, p: DMatrix<f64> },
    Ud { x: DVector<f64>, u: DMatrix<f64>, d: DVector<f64> },
    Srif { r: DMatrix<f64>, z: DVector<f64> },
}

/// What the last measurement update produced.
#[derive(Clone, Debug)]
pub struct UpdateInfo {
    /// ν = z − H x⁻
    pub innovation: DVector<f64>,
    /// S = H P⁻ Hᵀ + R
    pub innovation_cov: DMatrix<f64>,
    /// νᵀ S⁻¹ ν (for SRIF, the squared residual of the triangularization; for U-D, Σ νᵢ²/αᵢ of the scalar updates)
    pub nis: f64,
}

impl Repr {
    fn is_finite(&self) -> bool {
        let all = |m: &[f64]| m.iter().all(|v| v.is_finite());
        match self {
            Repr::Cov { x, p } => all(x.as_slice()) && all(p.as_slice()),
            Repr::Ud { x, u, d } => all(x.as_slice()) && all(u.as_slice()) && all(d.as_slice()),
            Repr::Srif { r, z } => all(r.as_slice()) && all(z.as_slice()),
        }
    }
}

#[derive(Clone, Debug)]
pub struct KalmanFilter {
    method: Method,
    repr: Repr,
    last: Option<UpdateInfo>,
}

fn check(name: &'static str, v: &[f64]) -> Result<(), EstError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(EstError::NonFinite(name))
    }
}

fn square(name: &str, m: &DMatrix<f64>, n: usize) -> Result<(), EstError> {
    if m.nrows() != n || m.ncols() != n {
        return Err(EstError::Shape(format!("{name} must be {n}×{n}, got {}×{}", m.nrows(), m.ncols())));
    }
    Ok(())
}

fn symmetric(name: &'static str, m: &DMatrix<f64>) -> Result<(), EstError> {
    let asym = (m - m.transpose()).abs().max();
    if asym > 1e-9 * m.abs().max().max(f64::MIN_POSITIVE) {
        return Err(EstError::BadParameter(match name {
            "R" => "R must be symmetric",
            "Q" => "Q must be symmetric",
            _ => "covariance must be symmetric",
        }));
    }
    Ok(())
}

/// The checks [`KalmanFilter::predict`] makes on (Φ, Q) of an n-state model: shapes, finiteness, symmetry of Q.
/// Loops over constant matrices call it once and then [`KalmanFilter::predict_unchecked`].
pub fn check_transition(n: usize, phi: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<(), EstError> {
    square("F", phi, n)?;
    square("Q", q, n)?;
    check("F", phi.as_slice())?;
    check("Q", q.as_slice())?;
    symmetric("Q", q)?;
    // every form needs Q ⪰ 0 (the U-D and SRIF forms factor it; the others would carry a negative variance on)
    ud_factor(q).map(|_| ()).map_err(|_| EstError::NotPositiveDefinite("Q (it must be positive semi-definite)"))
}

/// The checks [`KalmanFilter::update`] makes on (H, R) of an n-state model: shapes, finiteness, R symmetric and
/// positive definite. Loops over constant matrices call it once and then [`KalmanFilter::update_unchecked`].
pub fn check_measurement(n: usize, h: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<(), EstError> {
    let m = h.nrows();
    if h.ncols() != n {
        return Err(EstError::Shape(format!("H must be {m}×{n}, got {}×{}", h.nrows(), h.ncols())));
    }
    square("R", r, m)?;
    check("H", h.as_slice())?;
    check("R", r.as_slice())?;
    symmetric("R", r)?;
    lower_cholesky("R", r).map(|_| ())
}

/// U D Uᵀ factorization of a symmetric positive semi-definite matrix (Bierman 1977, Appendix V.A); zero pivots
/// leave their column of U at the unit vector.
pub fn ud_factor(p: &DMatrix<f64>) -> Result<(DMatrix<f64>, DVector<f64>), EstError> {
    let n = p.nrows();
    let mut u = DMatrix::<f64>::identity(n, n);
    let mut d = DVector::<f64>::zeros(n);
    let scale = p.abs().max().max(f64::MIN_POSITIVE);
    for j in (0..n).rev() {
        let mut dj = p[(j, j)];
        for k in j + 1..n {
            dj -= d[k] * u[(j, k)] * u[(j, k)];
        }
        if dj < -1e-12 * scale {
            return Err(EstError::NotPositiveDefinite("covariance (U-D factorization)"));
        }
        d[j] = dj.max(0.0);
        for i in 0..j {
            let mut s = p[(i, j)];
            for k in j + 1..n {
                s -= d[k] * u[(i, k)] * u[(j, k)];
            }
            // a zero pivot admits no coupling to it: for P ⪰ 0, |p_ij|² ≤ p_ii·p_jj. [[10, 10], [10, 0]] (det −100)
            // was factored as diag(10, 0) and the filters ran on with an indefinite Q (found by fuzzing)
            if d[j] == 0.0 && s.abs() > 1e-9 * scale {
                return Err(EstError::NotPositiveDefinite("covariance (U-D factorization)"));
            }
            u[(i, j)] = if d[j] > 0.0 { s / d[j] } else { 0.0 };
        }
    }
    Ok((u, d))
}

/// Upper-triangular factor of A by Householder QR (nalgebra); rows beyond the column count are dropped.
fn triangularize(a: DMatrix<f64>) -> DMatrix<f64> {
    a.qr().r()
}

/// (M + Mᵀ)/2: a covariance product symmetric in exact arithmetic only (A·Aᵀ and the Joseph form are not, to
/// rounding), returned exactly symmetric.
fn symmetrized(m: DMatrix<f64>) -> DMatrix<f64> {
    0.5 * (&m + m.transpose())
}

fn lower_cholesky(name: &'static str, m: &DMatrix<f64>) -> Result<DMatrix<f64>, EstError> {
    m.clone().cholesky().map(|c| c.l()).ok_or(EstError::NotPositiveDefinite(name))
}

impl KalmanFilter {
    /// From a state estimate and its covariance (symmetric positive definite).
    pub fn new(x0: DVector<f64>, p0: DMatrix<f64>, method: Method) -> Result<Self, EstError> {
        let n = x0.len();
        check("x0", x0.as_slice())?;
        check("P0", p0.as_slice())?;
        square("P0", &p0, n)?;
        symmetric("P0", &p0)?;
        let repr = match method {
            Method::Conventional | Method::Joseph => {
                lower_cholesky("P0", &p0)?;
                Repr::Cov { x: x0, p: p0 }
            }
            Method::Ud => {
                let (u, d) = ud_factor(&p0)?;
                Repr::Ud { x: x0, u, d }
            }
            Method::Srif => {
                // R̃ = L⁻¹ triangularized, with P0 = L Lᵀ: R̃ᵀR̃ = L⁻ᵀL⁻¹ = P0⁻¹
                let l = lower_cholesky("P0", &p0)?;
                let linv = l.solve_lower_triangular(&DMatrix::identity(n, n)).ok_or(EstError::Singular("P0"))?;
                let r = triangularize(linv);
                let z = &r * &x0;
                Repr::Srif { r, z }
            }
        };
        Ok(Self { method, repr, last: None })
    }

    /// A square-root information filter from R̃ (upper triangular or not; zero rows allowed for components with
    /// no prior information) and z̃ = R̃ x.
    pub fn from_information(r0: DMatrix<f64>, z0: DVector<f64>) -> Result<Self, EstError> {
        check("R0", r0.as_slice())?;
        check("z0", z0.as_slice())?;
        if r0.ncols() != z0.len() && r0.nrows() != z0.len() {
            return Err(EstError::Shape("information matrix and vector sizes differ".into()));
        }
        let n = r0.ncols();
        let mut a = DMatrix::<f64>::zeros(r0.nrows().max(n), n + 1);
        a.view_mut((0, 0), (r0.nrows(), n)).copy_from(&r0);
        a.view_mut((0, n), (r0.nrows(), 1)).copy_from(&z0);
        let t = triangularize(a);
        let r = t.view((0, 0), (n, n)).into_owned();
        let z = t.view((0, n), (n, 1)).column(0).into_owned();
        Ok(Self { method: Method::Srif, repr: Repr::Srif { r, z }, last: None })
    }

    #[must_use]
    pub fn method(&self) -> Method {
        self.method
    }

    #[must_use]
    pub fn dim(&self) -> usize {
        match &self.repr {
            Repr::Cov { x, .. } | Repr::Ud { x, .. } => x.len(),
            Repr::Srif { z, .. } => z.len(),
        }
    }

    /// The state estimate (SRIF: solves R̃x = z̃; an error while R̃ is singular).
    pub fn x(&self) -> Result<DVector<f64>, EstError> {
        match &self.repr {
            Repr::Cov { x, .. } | Repr::Ud { x, .. } => Ok(x.clone()),
            Repr::Srif { r, z } => {
                if (0..r.nrows()).any(|i| r[(i, i)].abs() <= 1e-300) {
                    return Err(EstError::Unobservable);
                }
                let x = r.solve_upper_triangular(z).ok_or(EstError::Unobservable)?;
                if !x.iter().all(|v| v.is_finite()) {
                    return Err(EstError::Overflow("the state from the square-root information factor"));
                }
                Ok(x)
            }
        }
    }

    /// The covariance (U-D: U D Uᵀ; SRIF: R̃⁻¹R̃⁻ᵀ).
    pub fn p(&self) -> Result<DMatrix<f64>, EstError> {
        match &self.repr {
            Repr::Cov { p, .. } => Ok(p.clone()),
            Repr::Ud { u, d, .. } => {
                let p = symmetrized(u * DMatrix::from_diagonal(d) * u.transpose());
                if !p.iter().all(|v| v.is_finite()) {
                    return Err(EstError::Overflow("the covariance from its U-D factors"));
                }
                Ok(p)
            }
            Repr::Srif { r, .. } => {
                let n = r.nrows();
                if (0..n).any(|i| r[(i, i)].abs() <= 1e-300) {
                    return Err(EstError::Unobservable);
                }
                let rinv = r.solve_upper_triangular(&DMatrix::identity(n, n)).ok_or(EstError::Unobservable)?;
                let p = symmetrized(&rinv * rinv.transpose());
                // a nearly singular information factor: P is beyond f64 even though R̃ is finite
                if !p.iter().all(|v| v.is_finite()) {
                    return Err(EstError::Overflow("the covariance from the square-root information factor"));
                }
                Ok(p)
            }
        }
    }

    /// U and D of the U-D form (None for the other forms).
    #[must_use]
    pub fn ud(&self) -> Option<(DMatrix<f64>, DVector<f64>)> {
        match &self.repr {
            Repr::Ud { u, d, .. } => Some((u.clone(), d.clone())),
            _ => None,
        }
    }

    /// R̃ and z̃ of the SRIF (None for the other forms).
    #[must_use]
    pub fn information(&self) -> Option<(DMatrix<f64>, DVector<f64>)> {
        match &self.repr {
            Repr::Srif { r, z } => Some((r.clone(), z.clone())),
            _ => None,
        }
    }

    /// The last update's innovation, its covariance and NIS.
    #[must_use]
    pub fn last_update(&self) -> Option<&UpdateInfo> {
        self.last.as_ref()
    }

    /// Replaces the state estimate, keeping the covariance (the EKF's x⁻ = f(x)).
    pub fn set_x(&mut self, x_new: &DVector<f64>) -> Result<(), EstError> {
        check("x", x_new.as_slice())?;
        if x_new.len() != self.dim() {
            return Err(EstError::Shape(format!("state must have {} elements", self.dim())));
        }
        match &mut self.repr {
            Repr::Cov { x, .. } | Repr::Ud { x, .. } => *x = x_new.clone(),
            Repr::Srif { r, z } => *z = &*r * x_new,
        }
        Ok(())
    }

    /// Time update with transition Φ and process-noise covariance Q.
    /// A step whose result overflows f64 (inputs of extreme magnitude) is refused with
    /// [`EstError::Overflow`] and leaves the filter as it was; so does any other error.
    pub fn predict(&mut self, phi: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<(), EstError> {
        check_transition(self.dim(), phi, q)?;
        let before = self.repr.clone();
        let r = self.predict_unchecked(phi, q);
        self.keep_if_finite(before, r, "the time update")
    }

    /// `r` if it succeeded with a finite state, else the filter as `before` and the error.
    fn keep_if_finite<T>(&mut self, before: Repr, r: Result<T, EstError>, what: &'static str) -> Result<T, EstError> {
        match r {
            Ok(v) if self.repr.is_finite() => Ok(v),
            Ok(_) => {
                self.repr = before;
                Err(EstError::Overflow(what))
            }
            Err(e) => {
                self.repr = before;
                Err(e)
            }
        }
    }

    /// [`predict`](Self::predict) without the input checks (shapes, finiteness, symmetry), for loops that checked
    /// their constant matrices once.
    pub fn predict_unchecked(&mut self, phi: &DMatrix<f64>, q: &DMatrix<f64>) -> Result<(), EstError> {
        let n = self.dim();
        match &mut self.repr {
            Repr::Cov { x, p } => {
                *x = phi * &*x;
                let pn = phi * &*p * phi.transpose() + q;
                *p = 0.5 * (&pn + pn.transpose());
            }
            Repr::Ud { x, u, d } => {
                *x = phi * &*x;
                let (uq, dq) = ud_factor(q)?;
                let (un, dn) = thornton(&(phi * &*u), d, &uq, &dq);
                *u = un;
                *d = dn;
            }
            Repr::Srif { r, z } => {
                let phi_inv =
                    phi.clone().try_inverse().ok_or(EstError::Singular("F (the SRIF time update needs Φ⁻¹)"))?;
                // Q = G Gᵀ with G from the U-D factors (columns with zero variance dropped)
                let (uq, dq) = ud_factor(q)?;
                let cols: Vec<usize> = (0..n).filter(|&j| dq[j] > 0.0).collect();
                let p = cols.len();
                let mut g = DMatrix::<f64>::zeros(n, p);
                for (k, &j) in cols.iter().enumerate() {
                    g.set_column(k, &(uq.column(j) * dq[j].sqrt()));
                }
                let rphi = &*r * &phi_inv;
                let mut a = DMatrix::<f64>::zeros(p + n, p + n + 1);
                a.view_mut((0, 0), (p, p)).fill_with_identity();
                a.view_mut((p, 0), (n, p)).copy_from(&(-(&rphi * &g)));
                a.view_mut((p, p), (n, n)).copy_from(&rphi);
                a.view_mut((p, p + n), (n, 1)).copy_from(&*z);
                let t = triangularize(a);
                *r = t.view((p, p), (n, n)).into_owned();
                *z = t.view((p, p + n), (n, 1)).column(0).into_owned();
            }
        }
        Ok(())
    }

    /// Measurement update with z = H x + v, v ~ N(0, R).
    pub fn update(&mut self, z: &DVector<f64>, h: &DMatrix<f64>, r: &DMatrix<f64>) -> Result<&UpdateInfo, EstError> {
        let (n, m) = (self.dim(), z.len());
        if h.nrows() != m {
            return Err(EstError::Shape(format!("z has {m} elements but H has {} rows", h.nrows())));
        }
        if h.ncols() != n {
            return Err(EstError::Shape(format!("H must have {n} columns (the state size), got {}", h.ncols())));
        }
        check_measurement(n, h, r)?;
        check("z", z.as_slice())?;
        let (before, last) = (self.repr.clone(), self.last.take());
        let done = self.update_unchecked(z, h, r).map(|_| ());
        if let Err(e) = self.keep_if_finite(before, done, "the measurement update") {
            self.last = last;
            return Err(e);
        }
        Ok(self.last.as_ref().expect("set by the update"))
    }

    /// [`update`](Self::update) without the input checks on H and R (z is still checked for finiteness by the
    /// caller), for loops that checked their constant matrices once.
    pub fn update_unchecked(
        &mut self,
        z: &DVector<f64>,
        h: &DMatrix<f64>,
        r: &DMatrix<f64>,
    ) -> Result<&UpdateInfo, EstError> {
        let n = self.dim();
        let m = z.len();
        let info = match &mut self.repr {
            Repr::Cov { x, p } => {
                let nu = z - h * &*x;
                let ph = &*p * h.transpose();
                let s = h * &ph + r;
                let s_inv = s.clone().try_inverse().ok_or(EstError::Singular("innovation covariance S"))?;
                let k = &ph * &s_inv;
                *x += &k * &nu;
                let ikh = DMatrix::<f64>::identity(n, n) - &k * h;
                *p = symmetrized(if self.method == Method::Joseph {
                    &ikh * &*p * ikh.transpose() + &k * r * k.transpose()
                } else {
                    &ikh * &*p
                });
                let nis = (nu.transpose() * &s_inv * &nu)[(0, 0)];
                UpdateInfo { innovation: nu, innovation_cov: s, nis }
            }
            Repr::Ud { x, u, d } => {
                let p = &*u * DMatrix::from_diagonal(d) * u.transpose();
                let nu = z - h * &*x;
                let s = h * &p * h.transpose() + r;
                let l = lower_cholesky("R", r)?;
                let hw = l.solve_lower_triangular(h).ok_or(EstError::Singular("R"))?;
                let zw = l.solve_lower_triangular(z).ok_or(EstError::Singular("R"))?;
                let mut nis = 0.0;
                for i in 0..m {
                    let hi = hw.row(i).transpose();
                    let nui = zw[i] - hi.dot(x);
                    let (k, alpha) = bierman(u, d, &hi, 1.0);
                    *x += &k * nui;
                    nis += nui * nui / alpha;
                }
                UpdateInfo { innovation: nu, innovation_cov: s, nis }
            }
            Repr::Srif { r: rt, z: zt } => {
                let xm = if (0..n).all(|i| rt[(i, i)].abs() > 1e-300) { rt.solve_upper_triangular(zt) } else { None };
                let (nu, s) = match &xm {
                    Some(xm) => {
                        let rinv = rt.solve_upper_triangular(&DMatrix::identity(n, n)).ok_or(EstError::Unobservable)?;
                        (z - h * xm, h * (&rinv * rinv.transpose()) * h.transpose() + r)
                    }
                    None => (DVector::from_element(m, f64::NAN), DMatrix::from_element(m, m, f64::NAN)),
                };
                let l = lower_cholesky("R", r)?;
                let hw = l.solve_lower_triangular(h).ok_or(EstError::Singular("R"))?;
                let zw = l.solve_lower_triangular(z).ok_or(EstError::Singular("R"))?;
                let mut a = DMatrix::<f64>::zeros(n + m, n + 1);
                a.view_mut((0, 0), (n, n)).copy_from(&*rt);
                a.view_mut((0, n), (n, 1)).copy_from(&*zt);
                a.view_mut((n, 0), (m, n)).copy_from(&hw);
                a.view_mut((n, n), (m, 1)).copy_from(&zw);
                let t = triangularize(a);
                *rt = t.view((0, 0), (n, n)).into_owned();
                *zt = t.view((0, n), (n, 1)).column(0).into_owned();
                let e = t[(n, n)];
                UpdateInfo { innovation: nu, innovation_cov: s, nis: e * e }
            }
        };
        self.last = Some(info);
        Ok(self.last.as_ref().expect("just set"))
    }
}

/// Bierman's scalar measurement update of U, D in place for measurement row h with variance r
/// (Bierman 1977, p. 78). Returns the gain K and the innovation variance α.
fn bierman(u: &mut DMatrix<f64>, d: &mut DVector<f64>, h: &DVector<f64>, r: f64) -> (DVector<f64>, f64) {
    let n = d.len();
    let f = u.transpose() * h;
    let v = DVector::from_fn(n, |i, _| d[i] * f[i]);
    let mut b = DVector::<f64>::zeros(n);
    let mut alpha = r + v[0] * f[0];
    d[0] *= r / alpha;
    b[0] = v[0];
    for j in 1..n {
        let beta = alpha;
        alpha += v[j] * f[j];
        let lambda = -f[j] / beta;
        d[j] *= beta / alpha;
        b[j] = v[j];
        for i in 0..j {
            let uij = u[(i, j)];
            u[(i, j)] = uij + b[i] * lambda;
            b[i] += v[j] * uij;
        }
    }
    (b / alpha, alpha)
}

/// Thornton's time update: U⁺D⁺U⁺ᵀ = W diag(D, D_q) Wᵀ with W = [ΦU, U_q], by modified weighted Gram–Schmidt on
/// the rows of W from the last up (Bierman 1977 §VI.2; Grewal & Andrews, *Kalman Filtering*, 4th ed., §7.6).
fn thornton(
    phi_u: &DMatrix<f64>,
    d: &DVector<f64>,
    uq: &DMatrix<f64>,
    dq: &DVector<f64>,
) -> (DMatrix<f64>, DVector<f64>) {
    let n = d.len();
    let mut w = DMatrix::<f64>::zeros(n, 2 * n);
    w.view_mut((0, 0), (n, n)).copy_from(phi_u);
    w.view_mut((0, n), (n, n)).copy_from(uq);
    let dt: Vec<f64> = d.iter().chain(dq.iter()).copied().collect();
    let mut u = DMatrix::<f64>::identity(n, n);
    let mut dn = DVector::<f64>::zeros(n);
    for k in (0..n).rev() {
        let c: Vec<f64> = (0..2 * n).map(|j| dt[j] * w[(k, j)]).collect();
        let dk: f64 = (0..2 * n).map(|j| w[(k, j)] * c[j]).sum();
        dn[k] = dk;
        if dk <= 0.0 {
            continue;
        }
        for i in 0..k {
            let uik: f64 = (0..2 * n).map(|j| w[(i, j)] * c[j]).sum::<f64>() / dk;
            u[(i, k)] = uik;
            for j in 0..2 * n {
                w[(i, j)] -= uik * w[(k, j)];
            }
        }
    }
    (u, dn)
}
