//! The analysis behind the results pages: which trials (`crate::trials::filters`), in which
//! groups (levels), counted and tallied (in SQL by `crate::trials::analysable`, or in memory
//! by cache), turned into statistics (report), drawn (charts) and downloaded (download, with
//! participants as pseudonyms); how every start ended (attrition), what the cutoff leaves
//! out (cutoff) and which replays a page links per group (exemplars).

pub mod attrition;
pub mod cache;
pub mod charts;
pub mod cutoff;
pub mod dataset;
pub mod dataset_description;
pub mod download;
pub mod download_limit;
pub mod exemplar;
pub mod exemplars;
pub mod levels;
pub mod pseudonym;
pub mod reference;
pub mod report;
