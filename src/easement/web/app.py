r"""The web application: one page and a JSON API over :mod:`easement.web.service`.

:func:`create_app` builds the FastAPI application that ``easement serve``
runs with uvicorn.  The page (``/``) and everything it loads (``/static/…``)
are served by easement itself, so it works with no internet access; so do the
API docs at ``/docs`` and ``/redoc`` (fastapi-offline serves their scripts).  The API
takes the command line's spec formats (:mod:`easement.io.spec`,
:mod:`easement.alignment.spec`) as JSON objects and is documented at
``/docs``:

========================  ===============================================================
``GET /api/limits``       the request limits (:class:`~easement.web.service.Limits`)
``GET /api/cases``        a spec for each of the paper's cases a–e
``GET /api/examples/alignment``  the example road (``examples/road_100kmh.toml``)
``POST /api/design``      design one transition, with samples for drawing
``POST /api/analysis``    evaluate it at abscissae or stations
``POST /api/alignment``   lay out, check and sample a route
``POST /api/export/design``      a file of one transition (DXF, STEP, IGES, IFC, …)
``POST /api/export/alignment``   a file of a route (DXF, IFC, LandXML, CSV, …)
``POST /api/spec/parse``  a spec file's text (TOML or JSON) → the spec object
``POST /api/spec/text``   a spec object → a spec file (TOML or JSON)
========================  ===============================================================

Bad input is answered with status 422 and a body
``{"detail": [{"loc": [...], "msg": ..., "type": ...}], "message": ..., "field": ...}``
whose ``message`` is the command line's one-line error and ``field`` the
spec field it names (``"start.angle"``, or ``null``).  A body larger than
:attr:`~easement.web.service.Limits.max_body_bytes` is refused with 413, an
export whose optional library is not installed with 501.
"""

from __future__ import annotations

import json
import math
from importlib import resources
from typing import Any, Literal

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import FileResponse, JSONResponse, Response
from fastapi.staticfiles import StaticFiles
from fastapi_offline import FastAPIOffline
from pydantic import BaseModel, ConfigDict, Field

from ..errors import EasementError
from . import service
from .service import LIMITS, FormatUnavailable, Limits, field_of

__all__ = ["create_app"]

_STATIC = resources.files("easement.web").joinpath("static")

_SPEC_DOC = ("A design spec: the keys of an `easement design` spec file (see easement.io.spec), as a JSON "
             "object: form, delta (m), case, degree, interior_knots, speed_kmh or speed (m/s), comfort_limit "
             "(m/s^3), start and end tables (y m, angle degrees, radius m or \"inf\", or curvature 1/m, smooth, "
             "curvature_rate 1/m^2) and place (easting, northing m, bearing degrees).")
_ALIGNMENT_DOC = ("An alignment spec: the keys of an `easement alignment` spec file (see easement.alignment.spec), "
                  "as a JSON object: name, start_station, speed_kmh, e_max, f_max, comfort_limit, start, end, pi "
                  "(a list of PI tables) and profile (with a vpi list).")
_CASE_C = {"case": "c", "delta": 559.0, "start": {"angle": 18.43494882292201, "radius": -995.0},
           "end": {"y": 0.0, "angle": 0.0, "radius": 497.5}}


#: Fields of a request beside its spec: an error naming one of them is located at the body's top level.
_REQUEST_FIELDS = ("samples", "x", "stations", "interval", "options")


class _Request(BaseModel):
    model_config = ConfigDict(extra="forbid")


class DesignRequest(_Request):
    """Design one transition."""

    spec: dict[str, Any] = Field(description=_SPEC_DOC, examples=[_CASE_C])
    samples: int = Field(200, description="about how many points to sample along the curve")
    compare: bool = Field(False, description="also design the other form (Bezier <-> B-spline) at its minimal degree")


class AnalysisRequest(_Request):
    """Evaluate one transition at abscissae or stations."""

    spec: dict[str, Any] = Field(description=_SPEC_DOC, examples=[_CASE_C])
    x: list[float] | None = Field(None, description="abscissae in m, in [0, delta]")
    stations: list[float] | None = Field(None, description="arc lengths from the start in m, in [0, length]")


class AlignmentRequest(_Request):
    """Lay out and check a route."""

    spec: dict[str, Any] = Field(description=_ALIGNMENT_DOC)
    samples: int = Field(48, description="points per polynomial span of a transition, 2 to 200")
    interval: float | None = Field(None, description="also the setting-out rows every interval m")


class DesignExportRequest(_Request):
    """A file of one transition."""

    spec: dict[str, Any] = Field(description=_SPEC_DOC, examples=[_CASE_C])
    format: Literal["dxf", "step", "iges", "ifc", "landxml", "csv", "json", "svg", "png"]
    name: str = Field("transition", description="the file name's stem and the curve's name")
    options: dict[str, Any] | None = Field(None, description="the writer's options, as `easement design` takes them, "
                                                             "e.g. {\"interval\": 5} for csv")


class AlignmentExportRequest(_Request):
    """A file of a route."""

    spec: dict[str, Any] = Field(description=_ALIGNMENT_DOC)
    format: Literal["dxf", "ifc", "landxml", "csv", "json", "svg", "png"]
    options: dict[str, Any] | None = Field(None, description="the writer's options, e.g. {\"interval\": 20} for csv")


class SpecParseRequest(_Request):
    """A spec file's text."""

    text: str = Field(description="the file's contents")
    syntax: Literal["toml", "json"] = "toml"


class SpecTextRequest(_Request):
    """A spec object to write as a file."""

    spec: dict[str, Any]
    syntax: Literal["toml", "json"] = "toml"
    name: str = Field("spec", description="the file name's stem")


def _error(status: int, message: str, loc: list, field: str | None) -> JSONResponse:
    return JSONResponse(status_code=status, content={
        "detail": [{"loc": loc, "msg": message, "type": "value_error"}], "message": message, "field": field,
    })


class _TooLarge(Exception):
    pass


class BodyLimit:
    """ASGI middleware: refuse a request body above ``max_bytes`` with 413, before it is read in full."""

    def __init__(self, app, max_bytes: int):
        self.app = app
        self.max_bytes = max_bytes

    async def __call__(self, scope, receive, send):
        if scope["type"] != "http":
            return await self.app(scope, receive, send)
        declared = dict(scope.get("headers") or []).get(b"content-length")
        if declared is not None and declared.isdigit() and int(declared) > self.max_bytes:
            return await self._refuse(send)
        seen = 0
        started = refused = False

        async def limited():
            nonlocal seen
            message = await receive()
            if message["type"] == "http.request":
                seen += len(message.get("body", b""))
                if seen > self.max_bytes:
                    raise _TooLarge
            return message

        async def tracked(message):
            nonlocal started, refused
            if seen > self.max_bytes and not started:
                # FastAPI turns the error raised while it reads the body into its own 400 answer: send 413 instead.
                if not refused:
                    refused = True
                    await self._refuse(send)
                return
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, limited, tracked)
        except _TooLarge:
            if not started and not refused:
                await self._refuse(send)

    async def _refuse(self, send):
        message = f"the request body is larger than this server's limit of {self.max_bytes} bytes"
        response = _error(413, message, ["body"], None)
        await send({"type": "http.response.start", "status": 413,
                    "headers": [(b"content-type", b"application/json"),
                                (b"content-length", str(len(response.body)).encode())]})
        await send({"type": "http.response.body", "body": response.body})


def _strict_json(value):
    """``value`` with the non-finite floats Python's JSON reader accepts (NaN, Infinity) as text, for strict JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return str(value)
    if isinstance(value, dict):
        return {key: _strict_json(item) for key, item in value.items()}
    if isinstance(value, list):
        return [_strict_json(item) for item in value]
    return value


def _download(name: str, data: bytes, media_type: str) -> Response:
    return Response(content=data, media_type=media_type,
                    headers={"Content-Disposition": f'attachment; filename="{name}"'})


def _example_alignment() -> dict:
    from ..io.mapping import read_mapping

    with resources.as_file(resources.files("easement").joinpath("data/road_100kmh.toml")) as path:
        mapping, _ = read_mapping(path, what="example")
    return mapping


def create_app(limits: Limits = LIMITS) -> FastAPI:
    """The FastAPI application: the page at ``/``, its files at ``/static``, the API under ``/api``.

    Parameters
    ----------
    limits : Limits
        Bounds on every request (:data:`easement.web.service.LIMITS` by default).
    """
    # FastAPIOffline: FastAPI whose /docs (Swagger UI) and /redoc load their scripts from this server, not a CDN.
    app = FastAPIOffline(
        title="easement",
        summary="Transition curves as nonparametric Bezier and B-spline curves (Sanchez-Reyes & Chacon 2018)",
        description=__doc__.split("\n\n")[0].replace("\n", " "),
    )

    @app.exception_handler(EasementError)
    async def _easement_error(request: Request, error: EasementError):
        message = " ".join(str(error).split())
        message = message.removeprefix("spec: ")  # the command line's file-name prefix; here there is no file
        if isinstance(error, FormatUnavailable):
            return _error(501, message, ["body", "format"], "format")
        field = field_of(message)
        parts = field.replace("[", ".").replace("]", "").split(".") if field else []
        where = ["body"] if parts[:1] and parts[0] in _REQUEST_FIELDS else ["body", "spec"]
        return _error(422, message, where + parts, field)

    @app.exception_handler(RequestValidationError)
    async def _validation_error(request: Request, error: RequestValidationError):
        errors = _strict_json(json.loads(json.dumps(error.errors(), default=str)))
        first = errors[0] if errors else {"loc": ["body"], "msg": "invalid request"}
        loc = [str(part) for part in first.get("loc", ())]
        where = ".".join(loc[1:]) if loc[:1] == ["body"] else ".".join(loc)
        message = f"{where or 'request'}: {first.get('msg', 'invalid value')}"
        if first.get("type") == "json_invalid":  # loc is ["body", character offset]: no field
            where = None
            message = (f"the request body is not valid JSON: {(first.get('ctx') or {}).get('error', 'decode error')} "
                       f"(at character {loc[1] if len(loc) > 1 else 0})")
        return JSONResponse(status_code=422, content={"detail": errors, "message": message,
                                                      "field": where or None})

    @app.get("/", include_in_schema=False)
    def page():
        with resources.as_file(_STATIC.joinpath("index.html")) as path:
            return FileResponse(path, media_type="text/html")

    with resources.as_file(_STATIC) as folder:
        app.mount("/static", StaticFiles(directory=folder), name="static")

    @app.get("/api/limits", summary="The limits on one request")
    def get_limits() -> dict:
        return {name: getattr(limits, name) for name in limits.__dataclass_fields__}

    @app.get("/api/cases", summary="A spec for each of the paper's cases a-e")
    def get_cases() -> dict:
        return service.case_specs()

    @app.get("/api/examples/alignment", summary="The example road at 100 km/h")
    def get_example_alignment() -> dict:
        return _example_alignment()

    @app.post("/api/design", summary="Design one transition and sample it for drawing")
    def post_design(request: DesignRequest) -> dict:
        return service.design_view(request.spec, samples=request.samples, compare=request.compare, limits=limits)

    @app.post("/api/analysis", summary="Evaluate one transition at abscissae or stations")
    def post_analysis(request: AnalysisRequest) -> dict:
        return service.analysis_view(request.spec, x=request.x, stations=request.stations, limits=limits)

    @app.post("/api/alignment", summary="Lay out, check and sample a route")
    def post_alignment(request: AlignmentRequest) -> dict:
        return service.alignment_view(request.spec, samples=request.samples, interval=request.interval,
                                      limits=limits)

    @app.post("/api/export/design", summary="A file of one transition", response_class=Response)
    def post_export_design(request: DesignExportRequest):
        name, data = service.export_design(request.spec, request.format, name=request.name,
                                           options=request.options, limits=limits)
        return _download(name, data, service.media_type(name, service.DESIGN_EXPORTS[request.format][1]))

    @app.post("/api/export/alignment", summary="A file of a route", response_class=Response)
    def post_export_alignment(request: AlignmentExportRequest):
        name, data = service.export_route(request.spec, request.format, options=request.options, limits=limits)
        return _download(name, data, service.media_type(name, service.ALIGNMENT_EXPORTS[request.format][1]))

    @app.post("/api/spec/parse", summary="A spec file's text as a spec object")
    def post_spec_parse(request: SpecParseRequest) -> dict:
        spec = service.parse_spec_text(request.text, request.syntax)
        return {"spec": spec, "kind": service.spec_kind(spec)}

    @app.post("/api/spec/text", summary="A spec object as a spec file", response_class=Response)
    def post_spec_text(request: SpecTextRequest):
        text = service.spec_text(request.spec, request.syntax)
        media = "application/toml" if request.syntax == "toml" else "application/json"
        stem = service.file_stem(request.name, "spec")
        return _download(f"{stem}.{request.syntax}", text.encode("utf-8"), media)

    app.add_middleware(BodyLimit, max_bytes=limits.max_body_bytes)
    return app
