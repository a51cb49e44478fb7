//! Fixed-size forms of the crate's own models, for the solver's specialised RK4 loop.

/// A model's equations in a fixed-size form (see [`StateSpaceModel::fixed_form`]): the solver
/// steps a wheel and a track that both have one in an RK4 loop over stack arrays, with the
/// right-hand side inlined, instead of over slices of a run-time length. Opaque: it repeats a
/// model's own arithmetic, so only the crate's models make one.
///
/// [`StateSpaceModel::fixed_form`]: super::StateSpaceModel::fixed_form
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FixedForm(pub(crate) Form);

/// The forms, each with the numbers its model's `derivative` and `output` use.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Form {
    /// The rational track of order 4 in its scaled companion form: `ω₀`, `a'₁ … a'₄`, `C'`.
    Chain4 {
        omega0: f64,
        a: [f64; 4],
        c: [f64; 4],
    },
    /// The rigid wheel: `1/M`.
    Rigid { inverse_mass: f64 },
    /// The mass–spring wheel: spring stiffness and damping, contact mass and wheel mass.
    MassSpring {
        stiffness: f64,
        damping: f64,
        contact_mass: f64,
        mass: f64,
    },
}
