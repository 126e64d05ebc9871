//! The web dashboard (issue #15): an HTML page at `/` whose script and style are
//! embedded in the binary (`server/assets/`), the study histories it plots
//! (`GET /v1/studies/{id}/history`), and ETags on the read endpoints so that the
//! page's polling costs a `304` when nothing changed.
//!
//! The pages need no token (they are static); their data comes from the `/v1`
//! read endpoints, which the page calls with the token it asked for once and keeps
//! in the tab's session storage.

pub mod etag;
pub mod history;
mod pages;

pub use pages::{APP_CSS, APP_JS, INDEX_HTML, router};
