"""AF-step benchmark of the TSD solver; prints JSON (same as `aerotsd bench --json`)."""

from aerotsd.bench import main_json

if __name__ == "__main__":
    print(main_json())
