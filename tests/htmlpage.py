"""A meal's summary.html read back with the standard library's HTML parser: its tables by
``id`` (rows of cell texts), its links and its embedded images (tests only)."""

from __future__ import annotations

from html.parser import HTMLParser


class Page(HTMLParser):
    def __init__(self, text: str):
        super().__init__()
        self.tables: dict[str, list[list[str]]] = {}
        self.texts: dict[str, str] = {}            # id → text of a non-table element
        self.links: list[str] = []
        self.images = 0
        self._table = self._row = self._cell = None
        self._open: list[tuple[str, str | None]] = []
        self.feed(text)
        self.close()

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self._table = self.tables.setdefault(a.get("id") or f"table{len(self.tables)}", [])
        elif tag == "tr" and self._table is not None:
            self._row = []
            self._table.append(self._row)
        elif tag in ("td", "th") and self._row is not None:
            self._cell = []
        elif tag == "a" and a.get("href"):
            self.links.append(a["href"])
        elif tag == "img" and (a.get("src") or "").startswith("data:image/png;base64,"):
            self.images += 1
        if a.get("id") and tag != "table":
            self.texts[a["id"]] = ""
        self._open.append((tag, a.get("id")))

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self._row.append("".join(self._cell).strip())
            self._cell = None
        elif tag == "table":
            self._table = self._row = None
        while self._open:
            t, _ = self._open.pop()
            if t == tag:
                break

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)
        for _, i in self._open:
            if i in self.texts:
                self.texts[i] += data

    def rows(self, table: str, header: bool = True) -> list[list[str]]:
        """The table's rows (the first, its header, left out unless ``header`` is false)."""
        return self.tables[table][1 if header else 0:]
