//! The HTTP surface: studies, the worker protocol and operations, with bearer-token
//! auth, a body-size limit, one tracing span per request, JSON errors everywhere and
//! a generated OpenAPI document.

pub mod error;
mod ops;
pub(crate) mod studies;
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
use rotor_api::error::codes;

/// What a bearer token may do. Each route group needs one role: the worker
/// protocol `Worker`, creating and cancelling studies `Submitter`, reading studies
/// `Reader` (unless reads are open), and the operator's routes (unpinning a
/// study's analysis build) `Admin`, which only the main token has.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Worker,
    Submitter,
    Reader,
    Admin,
}

/// The tokens the coordinator accepts, each with its roles.
#[derive(Debug, Clone, Default)]
pub struct Tokens(Vec<(String, Vec<Role>)>);

impl Tokens {
    /// The shortest token accepted (characters).
    pub const MIN_LEN: usize = 16;

    /// The main token (every role) and the optional per-role tokens: a submitter
    /// also reads. Each must be at least [`Self::MIN_LEN`] characters without
    /// whitespace, and all must differ.
    pub fn new(
        main: &str,
        worker: Option<&str>,
        submitter: Option<&str>,
        reader: Option<&str>,
    ) -> Result<Self, String> {
        let mut out = Vec::new();
        for (name, t, roles) in [
            (
                "token",
                Some(main),
                vec![Role::Worker, Role::Submitter, Role::Reader, Role::Admin],
            ),
            ("worker_token", worker, vec![Role::Worker]),
            (
                "submitter_token",
                submitter,
                vec![Role::Submitter, Role::Reader],
            ),
            ("reader_token", reader, vec![Role::Reader]),
        ] {
            let Some(t) = t else { continue };
            let n = t.chars().count();
            if t.trim().is_empty() {
                return Err(format!(
                    "{name}: blank; give a random string of at least {} characters, e.g. `openssl rand -hex 24`",
                    Self::MIN_LEN
                ));
            }
            if t.chars().any(char::is_whitespace) {
                return Err(format!(
                    "{name}: contains whitespace; a bearer token is one word"
                ));
            }
            if n < Self::MIN_LEN {
                return Err(format!(
                    "{name}: {n} characters, fewer than {}; give a random string, e.g. `openssl rand -hex 24`",
                    Self::MIN_LEN
                ));
            }
            if out.iter().any(|(o, _): &(String, Vec<Role>)| o == t) {
                return Err(format!(
                    "{name}: the same as another token; give each role its own"
                ));
            }
            out.push((t.to_string(), roles));
        }
        Ok(Self(out))
    }

    /// The roles of the presented token (empty if it is none of ours); compares
    /// every token in constant time.
    fn roles(&self, presented: &str) -> Vec<Role> {
        let mut roles = Vec::new();
        for (t, r) in &self.0 {
            if token_ok(presented.as_bytes(), t.as_bytes()) {
                roles.extend_from_slice(r);
            }
        }
        roles
    }
}

/// What every handler shares.
pub struct App {
    pub sched: Arc<Scheduler>,
    /// The accepted tokens and their roles.
    pub tokens: Tokens,
    /// Whether read endpoints are open (`--open-reads`); else they need a token
    /// with the `Reader` role.
    pub open_reads: bool,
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

/// The token of an `Authorization: Bearer <token>` header (the scheme is
/// case-insensitive, RFC 9110 §11.1).
fn bearer(req: &Request) -> Option<&str> {
    let v = req.headers().get(header::AUTHORIZATION)?.to_str().ok()?;
    let (scheme, token) = v.trim().split_once(char::is_whitespace)?;
    scheme
        .eq_ignore_ascii_case("bearer")
        .then(|| token.trim())
        .filter(|t| !t.is_empty())
}

async fn require_role(
    State((app, role)): State<(Arc<App>, Role)>,
    req: Request,
    next: Next,
) -> Response {
    let Some(t) = bearer(&req) else {
        return ApiError::unauthorized("missing bearer token: send Authorization: Bearer <token>")
            .into_response();
    };
    let roles = app.tokens.roles(t);
    if roles.contains(&role) {
        next.run(req).await
    } else if roles.is_empty() {
        ApiError::unauthorized("wrong bearer token").into_response()
    } else {
        let need = match role {
            Role::Worker => "worker",
            Role::Submitter => "submitter",
            Role::Reader => "reader",
            Role::Admin => "admin",
        };
        ApiError::new(
            StatusCode::FORBIDDEN,
            codes::FORBIDDEN,
            format!("this token does not have the {need} role this endpoint needs"),
        )
        .into_response()
    }
}

async fn not_found() -> ApiError {
    ApiError::not_found("no such endpoint; see /openapi.json")
}

async fn method_not_allowed() -> ApiError {
    ApiError::new(
        StatusCode::METHOD_NOT_ALLOWED,
        codes::METHOD_NOT_ALLOWED,
        "this endpoint does not take that method; see /openapi.json",
    )
}

/// The routes and their OpenAPI document, before state and layers.
pub fn api_routes(app: &Arc<App>) -> (Router<Arc<App>>, utoipa::openapi::OpenApi) {
    let auth = |role| middleware::from_fn_with_state((app.clone(), role), require_role);
    let writes = OpenApiRouter::new()
        .routes(routes!(studies::create))
        .routes(routes!(studies::cancel))
        .route_layer(auth(Role::Submitter));
    let admin = OpenApiRouter::new()
        .routes(routes!(studies::unpin))
        .route_layer(auth(Role::Admin));
    // Job results carry analysis outputs (a trim's periodic response), so the worker
    // protocol has its own, larger body limit.
    let worker = OpenApiRouter::new()
        .routes(routes!(workers::lease))
        .routes(routes!(workers::heartbeat))
        .routes(routes!(workers::complete))
        .routes(routes!(workers::complete_batch))
        .routes(routes!(workers::fail))
        .route_layer(DefaultBodyLimit::max(app.max_result_bytes))
        .route_layer(auth(Role::Worker));
    let mut reads = OpenApiRouter::new()
        .routes(routes!(studies::list))
        .routes(routes!(studies::get))
        .routes(routes!(studies::list_designs))
        .routes(routes!(studies::get_design))
        .routes(routes!(studies::iterations))
        .routes(routes!(studies::export))
        .routes(routes!(crate::dashboard::history::history))
        .route_layer(middleware::from_fn(crate::dashboard::etag::etag));
    if !app.open_reads {
        reads = reads.route_layer(auth(Role::Reader));
    }
    let ops = OpenApiRouter::new()
        .routes(routes!(ops::healthz))
        .routes(routes!(ops::metrics));
    OpenApiRouter::with_openapi(ApiDoc::openapi())
        .merge(writes)
        .merge(admin)
        .merge(worker)
        .merge(reads)
        .merge(ops)
        .split_for_parts()
}

/// The whole application: routes, `/openapi.json`, fallbacks, limits and tracing.
pub fn router(app: Arc<App>, max_body_bytes: usize) -> Router {
    let (routes, openapi) = api_routes(&app);
    let dashboard = crate::dashboard::router(app.clone());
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
        .layer(middleware::map_response(error::json_errors))
        .layer(
            tower_http::trace::TraceLayer::new_for_http().make_span_with(
                |req: &axum::http::Request<axum::body::Body>| {
                    tracing::info_span!("request", method = %req.method(), path = %req.uri().path())
                },
            ),
        )
        .with_state(app)
        .merge(dashboard)
}
