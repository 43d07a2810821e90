from undulate.cli import main

main()
