//! # pbi-cli
//!
//! The `pbi` binary's figures (SVG and PNG, [`plot`]); everything else a study needs is in
//! the `pbi-study` library.

pub mod plot;
