"""What a solved plan prints and draws: one module per problem of a plan file.

Each module is the handler of one ``problem`` of :mod:`contactmech.files.plan_problems`
(``solve``, ``format_result``, ``to_json``, ``write_plot``, ``write_animation`` and
``ANIMATES``, the protocol :mod:`contactmech.cli.plan` calls): :mod:`.balance`,
:mod:`.pivot`, :mod:`.trajopt` and :mod:`.push`. They sit below the command line, so the demo
report (:mod:`contactmech.report`) uses them too; the ``contactmech.cli.plan_*`` modules
re-export them.
"""
