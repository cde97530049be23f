//! Serving: on a listener the caller bound ([`serve`], for tests and embedding) or, from a
//! [`ServeConfig`], on its own runtime until Ctrl-C ([`run`], what `walkspec serve` calls).

use std::io::Write;
use std::net::SocketAddr;

use tokio::net::TcpListener;

use crate::config::{ServeConfig, ServeError, ServeState};
use crate::routes::router;

/// The line `run` prints first on stdout, exactly: `walkspec serve: listening on
/// http://ADDR/` with the bound address (the real port when port 0 was asked for).
pub fn listening_line(addr: SocketAddr) -> String {
    format!("walkspec serve: listening on http://{addr}/")
}

/// Serves [`router`]`(state)` on `listener` until the process ends (or the future is
/// dropped). Errors: the listener fails.
pub async fn serve(listener: TcpListener, state: ServeState) -> Result<(), ServeError> {
    axum::serve(listener, router(state)).await?;
    Ok(())
}

/// Binds `config.addr` on a new multi-threaded runtime, writes [`listening_line`] to `out`
/// (flushed), then serves until Ctrl-C (requests in flight are finished first).
///
/// Errors: [`ServeError::Bind`] when the address cannot be bound; [`ServeError::Io`] when
/// the runtime cannot start or serving fails.
pub fn run(config: ServeConfig, out: &mut dyn Write) -> Result<(), ServeError> {
    let runtime = tokio::runtime::Builder::new_multi_thread()
        .enable_all()
        .build()?;
    runtime.block_on(async move {
        let listener = TcpListener::bind(config.addr)
            .await
            .map_err(|source| ServeError::Bind {
                addr: config.addr,
                source,
            })?;
        let addr = listener.local_addr()?;
        writeln!(out, "{}", listening_line(addr))?;
        out.flush()?;
        let state = ServeState::from_config(&config);
        axum::serve(listener, router(state))
            .with_graceful_shutdown(async {
                let _ = tokio::signal::ctrl_c().await;
            })
            .await?;
        Ok(())
    })
}
