"""python -m gelparticles.cli"""
import sys

from . import main

sys.exit(main())
