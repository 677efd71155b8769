from lcptools.cli import main

raise SystemExit(main())
