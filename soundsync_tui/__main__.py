from soundsync_tui.cli import main

raise SystemExit(main())
