# SPDX-License-Identifier: Apache-2.0
from lcptools.cli import main

raise SystemExit(main())
