//! Presets: the TOML files that hold a gear pair, its operating point and the
//! solver settings — the schema, the key registry, parsing, validation,
//! `--set KEY=VALUE`, the built-in presets and writing.
//!
//! Conventions:
//! - Units are in the key names (`_mm`, `_deg`, `_rpm`, `_nm`, `_kg_m2`, `_mpa`,
//!   `_g_cm3`); `operating.error_amplitude` is the dimensionless f_e = e_a/b_c.
//! - Every settable key is declared once in the registry ([`keys`]) with its
//!   type, allowed range, unit, help and, where the explorer has one, its
//!   slider ([`sliders`]); [`Preset::validate`] checks every numeric key
//!   against it, so the schema, the CLI's `--set`, the terminal sliders and
//!   the error messages share one source of truth.
//! - Errors name the file, the line (when the key is in the file), the key, the
//!   value and the allowed range. Parsing never panics.
//!
//! | file | concept |
//! |---|---|
//! | `schema` | [`Preset`] and its tables, their defaults, conversions to the engines' inputs |
//! | `key` | what is known about one key ([`KeySpec`], [`KeyKind`]) and its slider ([`Slider`]) |
//! | `registry` | the declaration of every key: the key list, access slots and slider table |
//! | `slot` | the typed field behind one key |
//! | `literal` | the strict parsing of one `--set` value |
//! | `assign` | getting and setting one key ([`Preset::set`]) |
//! | `parse` | reading text and files, with lines ([`Origin`], [`line_of_key`]) |
//! | `error` | [`PresetError`] |
//! | `validate` | ranges, choices and cross-references ([`Preset::validate`]) |
//! | `builtin` | the built-in presets ([`BUILTIN`]) |
//! | `write` | TOML value tree and text |

mod assign;
mod builtin;
mod error;
mod key;
mod literal;
mod parse;
mod registry;
mod schema;
mod slot;
mod validate;
mod write;

pub use crate::range::Range;
pub use assign::{number_literal, sweep_values};
pub use builtin::{BUILTIN, builtin_names};
pub use error::PresetError;
pub use key::{KeyKind, KeySpec, Slider, Step};
pub use literal::{integer, number};
pub use parse::{Origin, line_of_key};
pub use registry::{
    HERTZ_NAMES, LOAD_WIDTH_NAMES, PAIR_NAMES, TOOTH_NAMES, WORM_NAMES, key_spec, keys, sliders,
};
pub use schema::{
    DimensionlessOverride, Inertia, MeshSection, Operating, PairSection, Preset, SolverSection,
    StiffnessOverride, VERSION,
};
