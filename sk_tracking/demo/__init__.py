"""The main-job demo's report: the summary and path plot of a run."""
