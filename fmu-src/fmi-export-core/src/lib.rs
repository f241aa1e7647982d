//! The version-neutral core of the project's FMU export layers: what an FMU is, whatever
//! the FMI version its host speaks. `fmi2-export` and `fmi3-export` are the ABI layers on
//! it; a model is written once against this crate (through either layer's re-exports)
//! and its shared library carries both versions' entry points.
//!
//! - [`model`]: the safe [`Model`] trait a model implements, its context and errors;
//! - [`vars`] and [`builder`]: the variable table, declared once with a [`ModelBuilder`];
//! - [`instance`]: an instance of a model, which checks every value before it is applied,
//!   and its FMU states (postcard body, CRC-32);
//! - [`state`]: the call-state tables of FMI 2.0 (`Func2`) and of the FMI 3.0 functions
//!   whose states differ (`Func3`);
//! - [`calls`]: the C side both versions share (null checks, slices, the panic guard, the
//!   functions whose work is the same in both);
//! - [`log`]: logging through the host's callback only;
//! - [`units`], [`fmi2_xml`]: the units of either description, and the FMI 2.0
//!   description whose hash is the GUID both versions carry;
//! - [`uri`]: the resource location as a path.

#![warn(missing_docs)]

pub mod builder;
pub mod calls;
pub mod fmi2_xml;
pub mod instance;
pub mod log;
pub mod model;
pub mod state;
pub mod units;
pub mod uri;
pub mod vars;

pub use builder::ModelBuilder;
pub use fmi2_abi;
pub use model::{Ctx, Model, ModelError, StepOutcome};
pub use vars::{BoolVar, Causality, IntVar, ModelInfo, RealVar, StrVar, Values, VarType};

/// Declares an FMU's variables once: each entry is a field of the handle struct and the
/// builder calls that declare it, and the list order is the value-reference order.
///
/// ```ignore
/// fmi_export_core::declare_variables! {
///     /// The handles of the model's variables.
///     struct Vars(b) {
///         gain: RealVar = b.real("gain").parameter(1.0).desc("gain").add(),
///         y: RealVar = b.real("y").output().add(),
///     }
/// }
/// let vars = Vars::declare(&mut builder);
/// ```
#[macro_export]
macro_rules! declare_variables {
    ($(#[$meta:meta])* $vis:vis struct $name:ident($b:ident) { $($(#[$fmeta:meta])* $field:ident : $ty:ty = $init:expr),* $(,)? }) => {
        $(#[$meta])*
        $vis struct $name {
            $($(#[$fmeta])* pub $field: $ty),*
        }

        impl $name {
            /// Declares every variable on the builder, in list order (value-reference order).
            pub fn declare($b: &mut $crate::ModelBuilder) -> Self {
                $(let $field: $ty = $init;)*
                $name { $($field),* }
            }
        }
    };
}

/// Declares `fn built() -> &'static (ModelInfo, Vars)`, the table built once by the given
/// function, and `fn vars() -> &'static Vars`, the handles the model reads and writes by.
#[macro_export]
macro_rules! variable_table {
    ($vars:ty, $build:path) => {
        fn built() -> &'static ($crate::ModelInfo, $vars) {
            static BUILT: std::sync::OnceLock<($crate::ModelInfo, $vars)> =
                std::sync::OnceLock::new();
            BUILT.get_or_init($build)
        }

        #[allow(dead_code)]
        fn vars() -> &'static $vars {
            &built().1
        }
    };
}
