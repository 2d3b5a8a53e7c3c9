//! The HTTP API (axum on a single-threaded tokio runtime of its own thread), described by
//! `src/serve/openapi.yaml`:
//!
//! | route | what |
//! |---|---|
//! | `GET /healthz` | 200 while the process runs |
//! | `GET /readyz` | 200 once ready, else 503 with the reasons |
//! | `GET /metrics` | OpenMetrics text ([`super::metrics`]) |
//! | `GET /api/v1/openapi.yaml` | the OpenAPI description |
//! | `GET /api/v1/status` | version, uptime, sources, backlog, last checkpoint, failed and pending inputs |
//! | `GET /api/v1/assets` | per asset: status, NE 107 health word, score, last window, diagnosis |
//! | `GET /api/v1/assets/{asset}/verdicts?since=S` | the asset's verdicts whose last window starts at or after `S` (s since the epoch, UTC) |
//! | `GET /api/v1/assets/{asset}/report` | the HTML report of the asset's latest logs ([`super::report`]) |
//! | `POST /api/v1/baselines/reload` | reads the baselines again (as SIGHUP) |

use std::collections::HashMap;
use std::net::TcpListener;
use std::sync::Arc;
use std::time::Duration;

use axum::Json;
use axum::Router;
use axum::extract::{Path, Query, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use serde_json::{Value, json};

use super::Shared;
use super::report::{NoReport, asset_report};

/// The OpenAPI description of the API.
pub const OPENAPI_YAML: &str = include_str!("openapi.yaml");

/// The running server.
#[derive(Debug)]
pub struct ServerHandle {
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl ServerHandle {
    /// Stops accepting connections and waits a moment for the open ones.
    pub fn stop(mut self) {
        if let Some(tx) = self.stop.take() {
            let _ = tx.send(());
        }
        if let Some(t) = self.thread.take() {
            for _ in 0..50 {
                if t.is_finished() {
                    let _ = t.join();
                    return;
                }
                std::thread::sleep(Duration::from_millis(20));
            }
        }
    }
}

/// The routes.
pub fn router(shared: Arc<Shared>) -> Router {
    Router::new()
        .route("/healthz", get(healthz))
        .route("/readyz", get(readyz))
        .route("/metrics", get(metrics))
        .route("/api/v1/openapi.yaml", get(openapi))
        .route("/api/v1/status", get(status))
        .route("/api/v1/assets", get(assets))
        .route("/api/v1/assets/{asset}/verdicts", get(verdicts))
        .route("/api/v1/assets/{asset}/report", get(report))
        .route("/api/v1/baselines/reload", post(reload))
        .with_state(shared)
}

/// Serves `router` on `listener` from a thread of its own.
pub fn spawn(listener: TcpListener, shared: Arc<Shared>) -> std::io::Result<ServerHandle> {
    listener.set_nonblocking(true)?;
    let runtime = tokio::runtime::Builder::new_current_thread()
        .enable_io()
        .build()?;
    let (tx, rx) = tokio::sync::oneshot::channel::<()>();
    let app = router(shared);
    let thread = std::thread::Builder::new()
        .name("gearcm-serve-http".into())
        .spawn(move || {
            runtime.block_on(async move {
                let listener = match tokio::net::TcpListener::from_std(listener) {
                    Ok(l) => l,
                    Err(e) => {
                        tracing::error!("the HTTP listener cannot be used: {e}");
                        return;
                    }
                };
                let served = axum::serve(listener, app)
                    .with_graceful_shutdown(async move {
                        let _ = rx.await;
                    })
                    .await;
                if let Err(e) = served {
                    tracing::error!("the HTTP server stopped: {e}");
                }
            });
        })?;
    Ok(ServerHandle {
        stop: Some(tx),
        thread: Some(thread),
    })
}

async fn healthz() -> Json<Value> {
    Json(json!({ "status": "ok" }))
}

async fn openapi() -> Response {
    ([(header::CONTENT_TYPE, "application/yaml")], OPENAPI_YAML).into_response()
}

async fn readyz(State(s): State<Arc<Shared>>) -> Response {
    let reasons = s.not_ready();
    if reasons.is_empty() {
        (
            StatusCode::OK,
            Json(json!({ "ready": true, "reasons": [] })),
        )
            .into_response()
    } else {
        (
            StatusCode::SERVICE_UNAVAILABLE,
            Json(json!({ "ready": false, "reasons": reasons })),
        )
            .into_response()
    }
}

async fn metrics(State(s): State<Arc<Shared>>) -> Response {
    (
        [(
            header::CONTENT_TYPE,
            "application/openmetrics-text; version=1.0.0; charset=utf-8",
        )],
        s.metrics.encode(),
    )
        .into_response()
}

async fn status(State(s): State<Arc<Shared>>) -> Json<Value> {
    let sources = s.sources.lock().map(|v| v.clone()).unwrap_or_default();
    let (files, feature_rows, flag_rows) = s.checkpoint.totals();
    let ready = s.not_ready().is_empty();
    let baselines = s.baselines().json();
    let state = s.state();
    Json(json!({
        "version": crate::VERSION,
        "uptime_s": s.started.elapsed().as_secs_f64(),
        "ready": ready,
        "sources": sources,
        "lake": s.config.lake.display().to_string(),
        "baselines": baselines,
        "backlog_files": s.metrics.backlog_files.get(),
        "analysed": { "files": files, "feature_rows": feature_rows, "flag_rows": flag_rows },
        "last_checkpoint_utc_s": state.last_checkpoint_utc_s,
        "failed": state.problems.values().collect::<Vec<_>>(),
        "pending": state.pending.values().collect::<Vec<_>>(),
    }))
}

async fn assets(State(s): State<Arc<Shared>>) -> Json<Value> {
    let state = s.state();
    let list: Vec<Value> = state
        .assets
        .iter()
        .filter_map(|(asset, entries)| {
            let e = entries.last()?;
            Some(json!({
                "asset": asset,
                "status": e.status,
                "health": e.health,
                "score": e.score,
                "finding": e.finding,
                "diagnosis": e.diagnosis,
                "last_window_utc_s": e.last_window_utc_s,
                "file": e.file,
                "logs": entries.len(),
            }))
        })
        .collect();
    Json(json!({ "assets": list }))
}

async fn verdicts(
    State(s): State<Arc<Shared>>,
    Path(asset): Path<String>,
    Query(query): Query<HashMap<String, String>>,
) -> Response {
    let since = match query.get("since").map(|v| v.parse::<f64>()) {
        None => f64::NEG_INFINITY,
        Some(Ok(v)) if v.is_finite() => v,
        Some(_) => {
            return (
                StatusCode::BAD_REQUEST,
                Json(json!({ "error": format!("since={}: expected seconds since the epoch (UTC)", query["since"]) })),
            )
                .into_response();
        }
    };
    let state = s.state();
    let Some(entries) = state.assets.get(&asset) else {
        return (
            StatusCode::NOT_FOUND,
            Json(json!({ "error": format!("no asset `{asset}`") })),
        )
            .into_response();
    };
    let list: Vec<&super::state::VerdictEntry> = entries
        .iter()
        .filter(|e| e.last_window_utc_s.unwrap_or(f64::NEG_INFINITY) >= since)
        .collect();
    Json(json!({ "asset": asset, "verdicts": list })).into_response()
}

async fn report(State(s): State<Arc<Shared>>, Path(asset): Path<String>) -> Response {
    let report = tokio::task::spawn_blocking(move || asset_report(&s, &asset)).await;
    match report {
        Ok(Ok(html)) => {
            ([(header::CONTENT_TYPE, "text/html; charset=utf-8")], html).into_response()
        }
        Ok(Err(NoReport::UnknownAsset(e))) => {
            (StatusCode::NOT_FOUND, Json(json!({ "error": e }))).into_response()
        }
        Ok(Err(NoReport::Unavailable(e))) => {
            (StatusCode::CONFLICT, Json(json!({ "error": e }))).into_response()
        }
        Err(e) => (
            StatusCode::INTERNAL_SERVER_ERROR,
            Json(json!({ "error": format!("the report failed: {e}") })),
        )
            .into_response(),
    }
}

async fn reload(State(s): State<Arc<Shared>>) -> Response {
    match s.reload_baselines() {
        Ok(b) => (
            StatusCode::OK,
            Json(json!({ "reloaded": true, "baselines": b })),
        )
            .into_response(),
        Err(e) => (
            StatusCode::UNPROCESSABLE_ENTITY,
            Json(json!({ "reloaded": false, "error": e })),
        )
            .into_response(),
    }
}
