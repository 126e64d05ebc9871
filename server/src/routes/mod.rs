//! The HTTP surface: studies, the worker protocol and operations, with bearer-token
//! auth, a body-size limit, one tracing span per request, JSON errors everywhere and
//! a generated OpenAPI document.

pub mod error;
mod ops;
mod studies;
pub mod views;
mod workers;

use axum::extract::{DefaultBodyLimit, Request, State};
use axum::http::{StatusCode, header};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::{Json, Router};
use std::sync::Arc;
use utoipa::OpenApi;
use utoipa::openapi::security::{HttpAuthScheme, HttpBuilder, SecurityScheme};
use utoipa_axum::router::OpenApiRouter;
use utoipa_axum::routes;

use crate::scheduler::Scheduler;
use error::ApiError;

/// What every handler shares.
pub struct App {
    pub sched: Arc<Scheduler>,
    /// The bearer token of worker and mutating endpoints.
    pub token: String,
    /// Whether read endpoints need the token too.
    pub auth_reads: bool,
    /// Body limit of the worker protocol (job results).
    pub max_result_bytes: usize,
}

#[derive(OpenApi)]
#[openapi(
    info(title = "rotor coordinator", description = "Design studies of hingeless-rotor blades: studies, designs, optimizer iterations, and the worker protocol."),
    modifiers(&BearerAuth)
)]
struct ApiDoc;

struct BearerAuth;

impl utoipa::Modify for BearerAuth {
    fn modify(&self, openapi: &mut utoipa::openapi::OpenApi) {
        let c = openapi.components.get_or_insert_with(Default::default);
        c.add_security_scheme(
            "bearer",
            SecurityScheme::Http(HttpBuilder::new().scheme(HttpAuthScheme::Bearer).build()),
        );
    }
}

/// Constant-time comparison of the presented token with ours.
fn token_ok(presented: &[u8], ours: &[u8]) -> bool {
    presented.len() == ours.len()
        && presented
            .iter()
            .zip(ours)
            .fold(0u8, |acc, (a, b)| acc | (a ^ b))
            == 0
}

async fn require_token(State(app): State<Arc<App>>, req: Request, next: Next) -> Response {
    let presented = req
        .headers()
        .get(header::AUTHORIZATION)
        .and_then(|v| v.to_str().ok())
        .and_then(|v| v.strip_prefix("Bearer "));
    match presented {
        None => ApiError::unauthorized("missing bearer token: send Authorization: Bearer <token>")
            .into_response(),
        Some(t) if token_ok(t.trim().as_bytes(), app.token.as_bytes()) => next.run(req).await,
        Some(_) => ApiError::unauthorized("wrong bearer token").into_response(),
    }
}

async fn not_found() -> ApiError {
    ApiError::not_found("no such endpoint; see /openapi.json")
}

async fn method_not_allowed() -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        "method_not_allowed",
        "this endpoint does not take that method; see /openapi.json",
    )
}

/// The routes and their OpenAPI document, before state and layers.
pub fn api_routes(app: &Arc<App>) -> (Router<Arc<App>>, utoipa::openapi::OpenApi) {
    let auth = middleware::from_fn_with_state(app.clone(), require_token);
    let writes = OpenApiRouter::new()
        .routes(routes!(studies::create))
        .routes(routes!(studies::cancel))
        .route_layer(auth.clone());
    // Job results carry analysis outputs (a trim's periodic response), so the worker
    // protocol has its own, larger body limit.
    let worker = OpenApiRouter::new()
        .routes(routes!(workers::lease))
        .routes(routes!(workers::heartbeat))
        .routes(routes!(workers::complete))
        .routes(routes!(workers::complete_batch))
        .routes(routes!(workers::fail))
        .route_layer(DefaultBodyLimit::max(app.max_result_bytes))
        .route_layer(auth.clone());
    let mut reads = OpenApiRouter::new()
        .routes(routes!(studies::list))
        .routes(routes!(studies::get))
        .routes(routes!(studies::list_designs))
        .routes(routes!(studies::get_design))
        .routes(routes!(studies::iterations))
        .routes(routes!(studies::export));
    if app.auth_reads {
        reads = reads.route_layer(auth);
    }
    let ops = OpenApiRouter::new()
        .routes(routes!(ops::healthz))
        .routes(routes!(ops::metrics));
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .merge(writes)
        .merge(worker)
        .merge(reads)
        .merge(ops)
        .split_for_parts()
}

/// The whole application: routes, `/openapi.json`, fallbacks, limits and tracing.
pub fn router(app: Arc<App>, max_body_bytes: usize) -> Router {
    let (routes, openapi) = api_routes(&app);
    let openapi = Arc::new(openapi);
    routes
        .route(
            "/openapi.json",
            axum::routing::get(move || {
                let o = openapi.clone();
                async move { Json((*o).clone()) }
            }),
        )
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(max_body_bytes))
        .layer(
            tower_http::trace::TraceLayer::new_for_http().make_span_with(
                |req: &axum::http::Request<axum::body::Body>| {
                    tracing::info_span!("request", method = %req.method(), path = %req.uri().path())
                },
            ),
        )
        .with_state(app)
}
