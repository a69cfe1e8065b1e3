"""CSV renderer for downloads (``?format=csv`` or ``Accept: text/csv``).

A view gives it ``{"columns": [...], "rows": [[...], ...]}``; anything else (an error body)
is written as ``field,message`` lines so a failed download still says what went wrong.
"""

from __future__ import annotations

import csv
import io

from rest_framework.renderers import BaseRenderer


class CSVRenderer(BaseRenderer):
    media_type = "text/csv"
    format = "csv"
    charset = "utf-8"

    def render(self, data, accepted_media_type=None, renderer_context=None) -> bytes:
        buffer = io.StringIO()
        writer = csv.writer(buffer, lineterminator="\n")
        if isinstance(data, dict) and "columns" in data and "rows" in data:
            writer.writerow(data["columns"])
            writer.writerows(data["rows"])
        elif isinstance(data, dict):
            writer.writerow(["field", "message"])
            for field, messages in data.items():
                for message in messages if isinstance(messages, list) else [messages]:
                    writer.writerow([field, message])
        return buffer.getvalue().encode(self.charset)
