"""Built-in plugins: thin ``@hookimpl`` modules, registered like third-party ones."""
