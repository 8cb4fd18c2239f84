import sys

from scene.cli import freeze_imports

from .cli import main

freeze_imports()
sys.exit(main())
