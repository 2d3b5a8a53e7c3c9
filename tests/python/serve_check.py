"""Independent checks of `gearcm serve` for its integration tests (tests/integration/serve.rs).

Usage:
    python serve_check.py metrics METRICS.txt
        Parses the OpenMetrics text of GET /metrics with prometheus_client's OpenMetrics parser
        (which refuses malformed exposition: a missing `# EOF`, a counter without `_total`, a bad
        label or value) and prints {"samples": {"name{label=value,...}": value, ...}}.
    python serve_check.py lake LAKE
        Reads LAKE/features and LAKE/flags with DuckDB (hive_partitioning) and prints, for each,
        {"rows": count(*), "distinct": count(DISTINCT (asset_id, file, channel, window_start_s))}.
    python serve_check.py openapi SPEC.yaml RESPONSES.json
        Checks each recorded response {"path", "method", "status", "content_type", "body"} against
        the OpenAPI 3.1 document SPEC.yaml: the path and method exist, the status is one the
        document lists, the content type is the one it lists, and a JSON body validates against
        the response schema (JSON Schema 2020-12, as OpenAPI 3.1 defines its schemas). Prints
        {"checked": N, "errors": [...]}.
"""

import json
import re
import sys


def metrics(path):
    from prometheus_client.openmetrics.parser import text_string_to_metric_families

    text = open(path, encoding="utf-8").read()
    samples = {}
    for family in text_string_to_metric_families(text):
        for s in family.samples:
            labels = ",".join(f"{k}={v}" for k, v in sorted(s.labels.items()))
            samples[f"{s.name}{{{labels}}}"] = s.value
    print(json.dumps({"samples": samples}))


def lake(root):
    import duckdb

    con = duckdb.connect()
    out = {}
    for dataset in ("features", "flags"):
        glob = f"{root.rstrip('/')}/{dataset}/**/*.parquet"
        rows, distinct = con.execute(
            f"SELECT count(*), count(DISTINCT (asset_id, file, channel, window_start_s)) "
            f"FROM read_parquet('{glob}', hive_partitioning = true, hive_types_autocast = false)"
        ).fetchone()
        out[dataset] = {"rows": rows, "distinct": distinct}
    print(json.dumps(out))


def openapi(spec_path, responses_path):
    import jsonschema
    import yaml
    from referencing import Registry, Resource
    from referencing.jsonschema import DRAFT202012

    spec = yaml.safe_load(open(spec_path, encoding="utf-8"))
    assert spec["openapi"].startswith("3.1"), spec["openapi"]
    # `#/components/schemas/X` resolves inside the document itself.
    resource = Resource.from_contents(spec, default_specification=DRAFT202012)
    registry = Registry().with_resource("urn:openapi", resource)
    responses = json.load(open(responses_path, encoding="utf-8"))
    errors = []
    for r in responses:
        template = None
        for p in spec["paths"]:
            pattern = "^" + re.sub(r"\{[^/]+\}", "[^/]+", p) + "$"
            if re.match(pattern, r["path"].split("?")[0]):
                template = p
        where = f'{r["method"]} {r["path"]} -> {r["status"]}'
        if template is None:
            errors.append(f"{where}: no such path in the document")
            continue
        op = spec["paths"][template].get(r["method"].lower())
        if op is None:
            errors.append(f"{where}: method not in the document")
            continue
        listed = op["responses"].get(str(r["status"]))
        if listed is None:
            errors.append(f"{where}: status not in the document")
            continue
        content = listed["content"]
        media = r["content_type"].split(";")[0].strip()
        if media not in content:
            errors.append(f"{where}: content type {media}, the document lists {list(content)}")
            continue
        schema = content[media]["schema"]
        if media == "application/json":
            body = json.loads(r["body"])
            wrapped = {"$ref": "urn:openapi#" + "/paths/" + template.replace("~", "~0").replace("/", "~1")
                       + f"/{r['method'].lower()}/responses/{r['status']}/content/application~1json/schema"}
            validator = jsonschema.Draft202012Validator(wrapped, registry=registry)
            for e in validator.iter_errors(body):
                errors.append(f"{where}: {e.json_path}: {e.message}")
        elif schema.get("type") == "string" and not isinstance(r["body"], str):
            errors.append(f"{where}: body is not text")
    print(json.dumps({"checked": len(responses), "errors": errors}))


def main():
    cmd = sys.argv[1]
    if cmd == "metrics":
        metrics(sys.argv[2])
    elif cmd == "lake":
        lake(sys.argv[2])
    elif cmd == "openapi":
        openapi(sys.argv[2], sys.argv[3])
    else:
        sys.exit(f"unknown command {cmd}")


if __name__ == "__main__":
    main()
