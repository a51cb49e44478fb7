//! Fixed-size forms of the crate's own models: the one copy of their equations, on arrays of
//! their state count. The models' slice methods (`derivative`, `output`) call these kernels, and
//! the solver's specialised RK4 loop calls them on stack arrays, so both loops compute the same
//! operations by construction.

/// A model's equations in a fixed-size form (see [`StateSpaceModel::fixed_form`]): the solver
/// steps a wheel and a track that both have one in an RK4 loop over stack arrays, with the
/// right-hand side inlined, instead of over slices of a run-time length. Opaque: it holds a
/// model's own arithmetic, so only the crate's models make one.
///
/// [`StateSpaceModel::fixed_form`]: super::StateSpaceModel::fixed_form
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedForm(pub(crate) Form);

/// The forms, each the kernel its model's `derivative` and `output` call.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Form {
    Chain4(Chain4),
    Rigid(Rigid),
    MassSpring(MassSpring),
}

/// A model's `derivative` and `output` on arrays of its state count `N`.
pub(crate) trait Part<const N: usize> {
    /// The output `y = C x`.
    fn output(&self, x: &[f64; N]) -> f64;
    /// `ẋ` for the input `u`.
    fn derivative(&self, x: &[f64; N], u: f64, dx: &mut [f64; N]);
}

/// The rational receptance of order 4 in its scaled companion form (`Rational`):
/// `ż = ω₀ (A' z + B' u)`, `y = C' z`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Chain4 {
    /// `ω₀`, rad/s.
    pub omega0: f64,
    /// `a'₁ … a'₄`.
    pub a: [f64; 4],
    /// `C'`.
    pub c: [f64; 4],
}

impl Part<4> for Chain4 {
    #[inline(always)]
    fn output(&self, z: &[f64; 4]) -> f64 {
        let c = &self.c;
        c[0] * z[0] + c[1] * z[1] + c[2] * z[2] + c[3] * z[3]
    }
    #[inline(always)]
    fn derivative(&self, z: &[f64; 4], u: f64, dz: &mut [f64; 4]) {
        let (w0, [a1, a2, a3, a4]) = (self.omega0, self.a);
        dz[0] = w0 * z[1];
        dz[1] = w0 * z[2];
        dz[2] = w0 * z[3];
        // the input (the contact force, the last value a step computes) enters last: two
        // operations after it instead of five on the step's critical path
        dz[3] = w0 * (u - (a4 * z[0] + a3 * z[1] + a2 * z[2] + a1 * z[3]));
    }
}

/// The rigid wheel (`RigidWheel`): states `[x, ẋ]`, `M ẍ = u`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Rigid {
    /// `1/M`, 1/kg: a multiplication, not a division, on the step's critical path.
    pub inverse_mass: f64,
}

impl Part<2> for Rigid {
    #[inline(always)]
    fn output(&self, x: &[f64; 2]) -> f64 {
        x[0]
    }
    #[inline(always)]
    fn derivative(&self, x: &[f64; 2], u: f64, dx: &mut [f64; 2]) {
        dx[0] = x[1];
        dx[1] = u * self.inverse_mass;
    }
}

/// The mass–spring wheel (`MassSpringWheel`): states `[x_c, ẋ_c, x, ẋ]` of the contact mass
/// and the wheel mass, joined by a spring and a damper; the input `u` drives the contact mass.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct MassSpring {
    /// N/m.
    pub stiffness: f64,
    /// N·s/m.
    pub damping: f64,
    /// kg.
    pub contact_mass: f64,
    /// kg.
    pub mass: f64,
}

impl Part<4> for MassSpring {
    #[inline(always)]
    fn output(&self, x: &[f64; 4]) -> f64 {
        x[0]
    }
    #[inline(always)]
    fn derivative(&self, x: &[f64; 4], u: f64, dx: &mut [f64; 4]) {
        let spring = self.stiffness * (x[2] - x[0]) + self.damping * (x[3] - x[1]);
        dx[0] = x[1];
        dx[1] = (spring + u) / self.contact_mass;
        dx[2] = x[3];
        dx[3] = -spring / self.mass;
    }
}

/// `x` as an array of `N` states: a model's slice methods are called with slices of its state
/// count (a shorter one is a caller's error, as an out-of-range index would be).
#[inline(always)]
pub(crate) fn states<const N: usize>(x: &[f64]) -> &[f64; N] {
    x.first_chunk()
        .expect("a state slice shorter than the model's state count")
}

/// [`states`] for the derivative's slice.
#[inline(always)]
pub(crate) fn states_mut<const N: usize>(x: &mut [f64]) -> &mut [f64; N] {
    x.first_chunk_mut()
        .expect("a state slice shorter than the model's state count")
}
