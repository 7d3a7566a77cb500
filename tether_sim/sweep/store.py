"""Resumable sweep results: one JSON line per finished case, keyed by the case's content hash.

Lines are appended and flushed as each chunk finishes, so a sweep that is stopped keeps every
finished case; on restart those keys are skipped. A line cut short by the stop is ignored.
"""
import json
from pathlib import Path


class ResultStore:
    def __init__(self, path: Path):
        self.path = Path(path)
        self.rows: dict[str, dict] = {}
        if self.path.exists():
            for line in self.path.read_text().splitlines():
                try:
                    row = json.loads(line)
                except json.JSONDecodeError:
                    continue
                self.rows[row['key']] = row

    def __contains__(self, key: str) -> bool:
        return key in self.rows

    def add(self, rows: list[dict]) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with self.path.open('a') as f:
            for row in rows:
                f.write(json.dumps(row) + '\n')
                self.rows[row['key']] = row
