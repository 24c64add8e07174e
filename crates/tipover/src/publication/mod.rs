//! The publication this tool reproduces: Mazzetto, Bietresato and Vidoni
//! (2013). Its parameters and circle study ([`mazzetto2013`]) and its own
//! stability index, reconstructed from its text and Table 4
//! ([`paper_index`], SPEC section 8).

pub mod mazzetto2013;
pub mod paper_index;
