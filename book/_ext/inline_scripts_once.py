"""Sphinx extension: every inline ``<script>`` of the book is written once per page.

Sphinx 7.4 (the last release Jupyter Book 1 accepts) writes twice each inline script that an
extension registers after ``Builder.init()`` with ``app.add_js_file(None, body=...)``:
``Sphinx.add_js_file`` hands the HTML builder ``filename=None``, and
``StandaloneHTMLBuilder.prepare_writing`` adds the registry's scripts again as
``filename=''``; ``None != ''``, so the builder's duplicate check lets the copy in. In this book
that is sphinx-thebe's ``const THEBE_JS_URL = ...`` (a page error, "Identifier 'THEBE_JS_URL'
has already been declared", on every page) and sphinx-togglebutton's selector. Upstream fixed it
in Sphinx 8.2 (pull request 13402) exactly so: the builder gets ``filename or ''``. This
extension applies the same one-line fix to the HTML builder of the build.
"""

from __future__ import annotations


def _normalize_inline_filename(app) -> None:
    builder = app.builder
    add_js_file = getattr(builder, "add_js_file", None)
    if add_js_file is None or getattr(add_js_file, "_inline_scripts_once", False):
        return

    def add_js_file_once(filename, **kwargs):
        return add_js_file(filename or "", **kwargs)

    add_js_file_once._inline_scripts_once = True
    builder.add_js_file = add_js_file_once


def setup(app):
    # before any other builder-inited handler registers an inline script (default priority 500)
    app.connect("builder-inited", _normalize_inline_filename, priority=1)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
