"""The plugin's config groups: Hydra reads ``reward/`` and ``experiment/`` here through the ``pafl.configs``
entry point (``pkg://pafl_example_plugin.configs`` on the search path, after pafl's ``configs/``)."""
