openapi: 3.1.0
info:
  title: gearcm serve
  description: >
    The HTTP API of `gearcm serve`, the gearbox condition-monitoring service: health, readiness,
    Prometheus metrics, the service's status, the verdict of each asset and its history, and
    the baseline reload. Bound to 127.0.0.1 by default. Served by the service itself at
    GET /api/v1/openapi.yaml.
  version: 1.0.0
  license:
    name: MIT OR Apache-2.0
paths:
  /healthz:
    get:
      summary: The process runs.
      responses:
        "200":
          description: Alive.
          content:
            application/json:
              schema:
                type: object
                required: [status]
                additionalProperties: false
                properties:
                  status: { const: ok }
  /readyz:
    get:
      summary: Ready to analyse (baselines loaded, lake writable, first inbox scan done).
      responses:
        "200":
          description: Ready.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Readiness" }
        "503":
          description: Not ready, with the reasons.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Readiness" }
  /metrics:
    get:
      summary: Prometheus metrics (OpenMetrics text).
      responses:
        "200":
          description: The metrics of this server's registry.
          content:
            application/openmetrics-text:
              schema: { type: string }
  /api/v1/openapi.yaml:
    get:
      summary: This document.
      responses:
        "200":
          description: The OpenAPI description.
          content:
            application/yaml:
              schema: { type: string }
  /api/v1/status:
    get:
      summary: Version, uptime, sources, backlog, last checkpoint, failed and pending inputs.
      responses:
        "200":
          description: The service's status.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Status" }
  /api/v1/assets:
    get:
      summary: The latest verdict of each asset.
      responses:
        "200":
          description: One entry per asset with at least one analysed log.
          content:
            application/json:
              schema:
                type: object
                required: [assets]
                additionalProperties: false
                properties:
                  assets:
                    type: array
                    items: { $ref: "#/components/schemas/AssetSummary" }
  /api/v1/assets/{asset}/verdicts:
    get:
      summary: The verdicts of an asset's logs, oldest first.
      parameters:
        - name: asset
          in: path
          required: true
          schema: { type: string }
        - name: since
          in: query
          required: false
          description: Only logs whose last window starts at or after this time (s since the epoch, UTC).
          schema: { type: number }
      responses:
        "200":
          description: The verdicts.
          content:
            application/json:
              schema:
                type: object
                required: [asset, verdicts]
                additionalProperties: false
                properties:
                  asset: { type: string }
                  verdicts:
                    type: array
                    items: { $ref: "#/components/schemas/Verdict" }
        "400":
          description: A `since` that is not a number.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Error" }
        "404":
          description: No such asset.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Error" }
  /api/v1/assets/{asset}/report:
    get:
      summary: The HTML report (as `gearcm report`) of the asset's latest five logs, read again from the inbox.
      parameters:
        - name: asset
          in: path
          required: true
          schema: { type: string }
      responses:
        "200":
          description: A self-contained HTML page.
          content:
            text/html:
              schema: { type: string }
        "404":
          description: No such asset.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Error" }
        "409":
          description: The asset has no baseline now, or none of its latest logs is in the inbox.
          content:
            application/json:
              schema: { $ref: "#/components/schemas/Error" }
  /api/v1/baselines/reload:
    post:
      summary: Reads the baseline files again (as SIGHUP); on failure the baselines in use stay.
      responses:
        "200":
          description: Reloaded.
          content:
            application/json:
              schema:
                type: object
                required: [reloaded, baselines]
                additionalProperties: false
                properties:
                  reloaded: { const: true }
                  baselines: { $ref: "#/components/schemas/Baselines" }
        "422":
          description: A baseline could not be read (the message names the file).
          content:
            application/json:
              schema:
                type: object
                required: [reloaded, error]
                additionalProperties: false
                properties:
                  reloaded: { const: false }
                  error: { type: string }
components:
  schemas:
    Error:
      type: object
      required: [error]
      additionalProperties: false
      properties:
        error: { type: string }
    Readiness:
      type: object
      required: [ready, reasons]
      additionalProperties: false
      properties:
        ready: { type: boolean }
        reasons:
          type: array
          items: { type: string }
    Baselines:
      type: object
      required: [default, per_asset]
      additionalProperties: false
      properties:
        default: { type: [string, "null"] }
        per_asset:
          type: object
          additionalProperties: { type: string }
    Problem:
      type: object
      required: [file, kind, reason]
      additionalProperties: false
      properties:
        file: { type: string }
        kind:
          enum: [part, growing, truncated_mcap, failed, no_baseline, duplicate]
        reason: { type: string }
    Status:
      type: object
      required: [version, uptime_s, ready, sources, lake, baselines, backlog_files, analysed,
                 last_checkpoint_utc_s, failed, pending]
      additionalProperties: false
      properties:
        version: { type: string }
        uptime_s: { type: number, minimum: 0 }
        ready: { type: boolean }
        sources:
          type: array
          items:
            type: object
            required: [kind, path, watching]
            additionalProperties: false
            properties:
              kind: { const: inbox }
              path: { type: string }
              watching: { type: string }
        lake: { type: string }
        baselines: { $ref: "#/components/schemas/Baselines" }
        backlog_files: { type: integer, minimum: 0 }
        analysed:
          type: object
          required: [files, feature_rows, flag_rows]
          additionalProperties: false
          properties:
            files: { type: integer, minimum: 0 }
            feature_rows: { type: integer, minimum: 0 }
            flag_rows: { type: integer, minimum: 0 }
        last_checkpoint_utc_s: { type: [number, "null"] }
        failed:
          type: array
          items: { $ref: "#/components/schemas/Problem" }
        pending:
          type: array
          items: { $ref: "#/components/schemas/Problem" }
    StatusWord:
      enum: [ok, alert, danger]
    Health:
      description: NAMUR NE 107 status signal (the OPC UA device health word).
      enum: [Normal, Maintenance required, Failure, Out of specification, Check function]
    AssetSummary:
      type: object
      required: [asset, status, health, score, finding, diagnosis, last_window_utc_s, file, logs]
      additionalProperties: false
      properties:
        asset: { type: string }
        status: { $ref: "#/components/schemas/StatusWord" }
        health: { $ref: "#/components/schemas/Health" }
        score: { type: number }
        finding: { type: string }
        diagnosis: { type: string }
        last_window_utc_s: { type: [number, "null"] }
        file: { type: string }
        logs: { type: integer, minimum: 1 }
    Verdict:
      type: object
      required: [file, asset, content, status, health, score, analysed, finding, diagnosis,
                 first_window_utc_s, last_window_utc_s, windows, verdict]
      additionalProperties: false
      properties:
        file: { type: string }
        asset: { type: string }
        content: { type: string, pattern: "^[0-9a-f]{32}$" }
        status: { $ref: "#/components/schemas/StatusWord" }
        health: { $ref: "#/components/schemas/Health" }
        score: { type: number }
        analysed: { type: boolean }
        finding: { type: string }
        diagnosis: { type: string }
        first_window_utc_s: { type: [number, "null"] }
        last_window_utc_s: { type: [number, "null"] }
        windows: { type: integer, minimum: 0 }
        verdict:
          description: The verdict as `gearcm compare --json` lists it under `logs`.
          type: object
          required: [file, status, score, analysed, diagnosis, finding, channels]
