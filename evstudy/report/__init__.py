"""Exports of an architecture comparison: its tables as an XLSX workbook or a zip of CSV files,
and the trade-study report for a design review (a printable page and the same page as a PDF).

Every figure comes from tradestudy.figures (through tradestudy.comparison), so a file holds the
numbers the comparison page shows, from the same runs; ``study.py`` gathers them once, ``files.py``
writes the spreadsheet files, ``charts.py`` draws the report's charts as SVG and ``views.py``
answers the requests.
"""
