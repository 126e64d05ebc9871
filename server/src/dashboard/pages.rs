//! The dashboard's pages and assets, all embedded in the binary at build time.
//!
//! Every page is the same shell (`index.html`); its script reads the path
//! (`/`, `/studies/{id}`, `/studies/{id}/designs/{index}`) and fetches the data
//! from `/v1`. A study that does not exist gets the shell with status 404 and
//! `data-status="404"`, which the script shows as the not-found page.

use axum::Router;
use axum::extract::{Path, State};
use axum::http::{HeaderMap, StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::get;
use std::sync::Arc;

use super::etag::{conditional, tag_of};
use crate::routes::App;
use crate::routes::error::ApiError;
use crate::store::studies;

/// The page shell.
pub const INDEX_HTML: &str = include_str!("../../assets/index.html");
/// The script: routing, fetching with the token, the SVG charts.
pub const APP_JS: &str = include_str!("../../assets/app.js");
/// The style sheet.
pub const APP_CSS: &str = include_str!("../../assets/app.css");

/// The status marker in the shell that a 404 page changes.
const STATUS_MARK: &str = "data-status=\"200\"";

/// An embedded file with its content type, tagged so that a reload costs a 304.
fn asset(headers: &HeaderMap, body: &'static str, content_type: &'static str) -> Response {
    let ok = (
        [
            (header::CONTENT_TYPE, content_type),
            (header::CACHE_CONTROL, "no-cache"),
            (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        ],
        body,
    )
        .into_response();
    conditional(headers, &tag_of(body.as_bytes()), ok)
}

/// The shell with status 200, or 404 marked in it.
fn shell(status: StatusCode) -> Response {
    let html = if status == StatusCode::OK {
        INDEX_HTML.to_string()
    } else {
        INDEX_HTML.replacen(
            STATUS_MARK,
            &format!("data-status=\"{}\"", status.as_u16()),
            1,
        )
    };
    (
        status,
        [
            (header::CONTENT_TYPE, "text/html; charset=utf-8"),
            (header::CACHE_CONTROL, "no-cache"),
            // Nothing but our own script and style; no inline script, no frames.
            (
                header::CONTENT_SECURITY_POLICY,
                "default-src 'self'; style-src 'self' 'unsafe-inline'; img-src 'self' data: blob:; frame-ancestors 'none'",
            ),
        ],
        html,
    )
        .into_response()
}

/// The studies list.
async fn index() -> Response {
    shell(StatusCode::OK)
}

/// Whether the study exists: its page, or the 404 page. (The id is a random
/// 128-bit value, so this tells a visitor without a token nothing useful.)
async fn study_page(app: &App, id: &str) -> Response {
    let found = match app.sched.store().read().await {
        Ok(mut c) => studies::get(&mut c, id).await.map(|s| s.is_some()),
        Err(e) => Err(e),
    };
    match found {
        Ok(true) => shell(StatusCode::OK),
        Ok(false) => shell(StatusCode::NOT_FOUND),
        Err(e) => {
            tracing::error!(error = %e, "dashboard: reading the study");
            shell(StatusCode::INTERNAL_SERVER_ERROR)
        }
    }
}

async fn study(State(app): State<Arc<App>>, Path(id): Path<String>) -> Response {
    study_page(&app, &id).await
}

async fn design(
    State(app): State<Arc<App>>,
    Path((id, index)): Path<(String, String)>,
) -> Response {
    if index.parse::<u32>().is_err() {
        return shell(StatusCode::NOT_FOUND);
    }
    study_page(&app, &id).await
}

/// Another method on a page: the coordinator's JSON 405, as on every route.
async fn method_not_allowed() -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        "method_not_allowed",
        "the dashboard's pages take GET only",
    )
}

/// The dashboard's routes with their state: pages and assets, each GET only,
/// none behind a token.
pub fn router(app: Arc<App>) -> Router {
    Router::new()
        .route("/", get(index))
        .route("/studies/{id}", get(study))
        .route("/studies/{id}/designs/{index}", get(design))
        .route(
            "/assets/app.js",
            get(|h: HeaderMap| async move { asset(&h, APP_JS, "text/javascript; charset=utf-8") }),
        )
        .route(
            "/assets/app.css",
            get(|h: HeaderMap| async move { asset(&h, APP_CSS, "text/css; charset=utf-8") }),
        )
        .method_not_allowed_fallback(method_not_allowed)
        .layer(
            tower_http::trace::TraceLayer::new_for_http().make_span_with(
                |req: &axum::http::Request<axum::body::Body>| {
                    tracing::info_span!("page", method = %req.method(), path = %req.uri().path())
                },
            ),
        )
        .with_state(app)
}
