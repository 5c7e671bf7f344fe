from foonplan.cli import main

main()
