"""The browser app (figures for its views: feederplan.app.figures)."""
