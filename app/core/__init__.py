"""The service's FastAPI-free core: settings, database, models, job kinds, vessels, campaigns, transit
plans, squat studies and the send-only dispatcher. The API (``app.api``), the workers (``workers``) and
the CLI build on it; it imports neither (``.importlinter``) and raises domain errors
(:mod:`app.core.errors`, ``solvers.errors.InputError``) that ``app.problems`` maps to HTTP."""
