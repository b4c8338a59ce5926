"""scripts/report.py's modules, one job each:

  plan          the jobs of --all, per size
  runner        running them: the programs, the staging folder, the manifest
  data          the JSON read back, and everything that knows its shapes by dict key
  page          the Markdown page and its plots, number formats
  plots         drawing each plot
  sections      the sections' tables and text
  results       results.md: its sections in order
  readme        README's headline block
  render        writing results.md and the block, or checking them against a regeneration
  report_files  --out: a report of the files given
  errors        stopping with a message and an exit code
"""
